// Paths into a case, in the form the Rust validation uses: `oscillators[2].md_m`,
// `well.trajectory.kop_md_m`. Pure functions, no DOM.

/** 'a.b[2].c' → ['a', 'b', 2, 'c'] */
export function parsePath(path) {
  const out = [];
  for (const part of path.split('.')) {
    if (!part) continue;
    const m = part.match(/^([^[\]]*)((?:\[\d+\])*)$/);
    if (!m) {
      out.push(part);
      continue;
    }
    if (m[1]) out.push(m[1]);
    for (const idx of m[2].matchAll(/\[(\d+)\]/g)) out.push(Number(idx[1]));
  }
  return out;
}

/** ['a', 'b', 2, 'c'] → 'a.b[2].c' */
export function joinPath(parts) {
  let s = '';
  for (const p of parts) {
    if (typeof p === 'number') s += `[${p}]`;
    else s += s ? `.${p}` : p;
  }
  return s;
}

export function getPath(obj, path) {
  let v = obj;
  for (const k of parsePath(path)) {
    if (v == null) return undefined;
    v = v[k];
  }
  return v;
}

/** Set a value; `undefined` deletes the key (optional fields). Creates objects on the way. */
export function setPath(obj, path, value) {
  const parts = parsePath(path);
  let v = obj;
  for (let i = 0; i < parts.length - 1; i++) {
    if (v[parts[i]] == null) v[parts[i]] = typeof parts[i + 1] === 'number' ? [] : {};
    v = v[parts[i]];
  }
  const last = parts[parts.length - 1];
  if (value === undefined) {
    if (Array.isArray(v)) v.splice(last, 1);
    else delete v[last];
  } else {
    v[last] = value;
  }
}

/** The path and its ancestors, longest first: 'a[1].b' → ['a[1].b', 'a[1]', 'a']. */
export function ancestors(path) {
  const parts = parsePath(path);
  const out = [];
  for (let n = parts.length; n > 0; n--) out.push(joinPath(parts.slice(0, n)));
  return out;
}
