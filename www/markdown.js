// A small Markdown reader for the Model panel (docs/model.md): headings, paragraphs, lists and
// tables, with `code` and *emphasis* inline. It builds DOM nodes with textContent only, so the
// document's text can never become markup.

function inline(parent, text) {
  const re = /`([^`]+)`|\*([^*\s][^*]*)\*/g;
  let at = 0;
  for (const m of text.matchAll(re)) {
    if (m.index > at) parent.append(text.slice(at, m.index));
    const el = document.createElement(m[1] !== undefined ? 'code' : 'em');
    el.textContent = m[1] ?? m[2];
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

/** Render Markdown text into a DocumentFragment. `headingShift` demotes headings (1 → h2 …). */
export function renderMarkdown(text, headingShift = 1) {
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
