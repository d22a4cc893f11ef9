// File downloads: a Blob offered as a file, and a safe file name from a case name. (The CSV
// text of every export is written by the solver, in the command line's layout: solver.js.)

/** Offer a Blob as a file download. */
export function download(blob, filename) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** A safe file name stem from a case name. */
export function fileStem(name) {
  const s = String(name || 'slidelab')
    .toLowerCase()
    .replace(/[^a-z0-9]+/g, '-')
    .replace(/^-+|-+$/g, '');
  return (s || 'slidelab').slice(0, 60);
}
