// Embedding: the iframe snippet for the current case. Pure functions, no DOM, tested in Node.

const ATTR_ESCAPES = { '&': '&amp;', '"': '&quot;', '<': '&lt;', '>': '&gt;', "'": '&#39;' };
const escapeAttr = (s) => String(s).replace(/[&"<>']/g, (c) => ATTR_ESCAPES[c]);

/**
 * The embed URL: the page's address with ?embed=1&charts=… (and its units=…), and the case's
 * fragment; with `live`, ?mode=live instead (the live display alone, on the same case).
 */
export function embedUrl(pageUrl, fragment, charts, live = false) {
  const u = new URL(pageUrl);
  const units = u.searchParams.get('units');
  u.search = '';
  u.hash = '';
  if (live) u.searchParams.set('mode', 'live');
  else {
    u.searchParams.set('embed', '1');
    if (charts?.length) u.searchParams.set('charts', charts.join(','));
  }
  if (units) u.searchParams.set('units', units);
  return `${u.href.replace(/%2C/g, ',')}${fragment || ''}`;
}

/** The address of the full page for the same case ("open in SlideLab"). */
export function fullPageUrl(pageUrl) {
  const u = new URL(pageUrl);
  u.searchParams.delete('embed');
  u.searchParams.delete('charts');
  u.searchParams.delete('mode');
  return u.href;
}

/**
 * The HTML snippet that embeds SlideLab with the given charts.
 * @param {{pageUrl: string, fragment?: string, charts?: string[], live?: boolean, width?: number, height?: number, title?: string}} o
 */
export function embedSnippet({ pageUrl, fragment = '', charts = [], live = false, width = 800, height = 0, title = 'SlideLab' }) {
  // A first guess of the height (name, summary strip, then each chart at about half the width; the
  // live display's controls and tracks); a chart embed posts its real height to the host page
  // ({type: 'slidelab-size', height}).
  const n = Math.max(1, charts.length || 1);
  const h = height || (live ? 820 : Math.min(2400, 140 + Math.round(0.48 * width) * n));
  const src = embedUrl(pageUrl, fragment, charts, live);
  return `<iframe src="${escapeAttr(src)}" width="${Math.round(width)}" height="${Math.round(h)}" title="${escapeAttr(title)}" style="border:1px solid #d6dbe3;max-width:100%" loading="lazy"></iframe>`;
}
