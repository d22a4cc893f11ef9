// Building DOM elements from data, never from HTML: text goes in through textContent, so
// nothing typed into a case or a link can become markup.

/**
 * el('td', {class: 'x', text: 'y'}, child…): attributes from strings, properties (events,
 * checked, value) from everything else; false, null and undefined are left out.
 */
export function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k in e && typeof v !== 'string') e[k] = v;
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children) if (c) e.append(c);
  return e;
}

/** A "?" button that shows and hides a help text (aria-expanded, aria-controls). */
export function helpButton(help, name) {
  const b = el('button', {
    type: 'button',
    class: 'mini help-btn',
    text: '?',
    'aria-label': `Help: ${name}`,
    'aria-expanded': 'false',
    'aria-controls': help.id,
  });
  b.addEventListener('click', () => {
    help.hidden = !help.hidden;
    b.setAttribute('aria-expanded', String(!help.hidden));
  });
  return b;
}
