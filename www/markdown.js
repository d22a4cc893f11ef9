// A small Markdown reader for the Model panel (docs/model.md): headings, paragraphs, lists and
// tables, with `code`, *emphasis* and $equations$ inline. It builds DOM nodes with textContent
// only, so the document's text can never become markup; an equation is the MathML the build
// typeset from it (scripts/model-math.mjs).

/** The equations typeset at build time (model-math.json: "inline:TeX" / "display:TeX" → MathML). */
let MATH = {};

/** The MathML element of a TeX span, from the build's map, or null when it has none. */
function mathElement(tex, display) {
  const mathml = MATH[`${display ? 'display' : 'inline'}:${tex.trim()}`];
  if (typeof mathml !== 'string' || !mathml.startsWith('<math')) return null;
  // Parsed as XML in the MathML namespace: markup made by the build from docs/model.md, never
  // from a case or a link; anything but one <math> element is dropped.
  const doc = new DOMParser().parseFromString(mathml, 'application/xml');
  const root = doc.documentElement;
  if (root.namespaceURI !== 'http://www.w3.org/1998/Math/MathML' || root.localName !== 'math') return null;
  return document.importNode(root, true);
}

function inline(parent, text) {
  const re = /`([^`]+)`|\$\$([^$]+)\$\$|\$([^$]+)\$|\*([^*\s][^*]*)\*/g;
  let at = 0;
  for (const m of text.matchAll(re)) {
    if (m.index > at) parent.append(text.slice(at, m.index));
    const tex = m[2] ?? m[3];
    if (tex !== undefined) {
      // An equation: its MathML, or its TeX as code when the build made none.
      const math = mathElement(tex, m[2] !== undefined);
      if (math) parent.append(math);
      else parent.append(Object.assign(document.createElement('code'), { textContent: tex }));
      at = m.index + m[0].length;
      continue;
    }
    const el = document.createElement(m[1] !== undefined ? 'code' : 'em');
    el.textContent = m[1] ?? m[4];
    parent.append(el);
    at = m.index + m[0].length;
  }
  if (at < text.length) parent.append(text.slice(at));
  return parent;
}

const cells = (line) =>
  line
    .trim()
    .replace(/^\|/, '')
    .replace(/\|$/, '')
    .split('|')
    .map((c) => c.trim());

/**
 * Render Markdown text into a DocumentFragment. `headingShift` demotes headings (1 → h2 …);
 * `math` is the build's map of typeset equations ($…$ and $$…$$ spans).
 */
export function renderMarkdown(text, headingShift = 1, math = {}) {
  MATH = math || {};
  const frag = document.createDocumentFragment();
  const lines = text.replace(/\r\n?/g, '\n').split('\n');
  let i = 0;
  const el = (tag, t) => inline(document.createElement(tag), t);
  while (i < lines.length) {
    const line = lines[i];
    if (!line.trim()) {
      i++;
      continue;
    }
    const h = line.match(/^(#{1,6})\s+(.*)$/);
    if (h) {
      frag.append(el(`h${Math.min(6, h[1].length + headingShift)}`, h[2]));
      i++;
      continue;
    }
    if (/^\s*\|/.test(line)) {
      const table = document.createElement('table');
      table.className = 'md-table';
      const head = cells(line);
      i++;
      if (i < lines.length && /^\s*\|[\s:|-]+\|\s*$/.test(lines[i])) i++;
      const thead = document.createElement('thead');
      const tr = document.createElement('tr');
      for (const c of head) tr.append(el('th', c));
      thead.append(tr);
      const tbody = document.createElement('tbody');
      while (i < lines.length && /^\s*\|/.test(lines[i])) {
        const row = document.createElement('tr');
        for (const c of cells(lines[i])) row.append(el('td', c));
        tbody.append(row);
        i++;
      }
      table.append(thead, tbody);
      frag.append(table);
      continue;
    }
    if (/^\s*[-*]\s+/.test(line)) {
      const ul = document.createElement('ul');
      while (i < lines.length && /^\s*[-*]\s+/.test(lines[i])) {
        let item = lines[i].replace(/^\s*[-*]\s+/, '');
        i++;
        while (i < lines.length && /^\s{2,}\S/.test(lines[i]) && !/^\s*[-*]\s+/.test(lines[i])) {
          item += ` ${lines[i].trim()}`;
          i++;
        }
        ul.append(el('li', item));
      }
      frag.append(ul);
      continue;
    }
    let para = line.trim();
    i++;
    while (i < lines.length && lines[i].trim() && !/^(#{1,6}\s|\s*\||\s*[-*]\s+)/.test(lines[i])) {
      para += ` ${lines[i].trim()}`;
      i++;
    }
    frag.append(el('p', para));
  }
  return frag;
}
