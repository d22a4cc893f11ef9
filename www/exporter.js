// Exports: CSV of every series (SI, units in the headers, full resolution: nothing decimated),
// and file downloads. The CSV builders are pure functions.

const fmt = (v) => (Number.isFinite(v) ? String(v) : '');

/** CSV text from column names and equal-length columns. */
export function toCsv(headers, columns) {
  const n = Math.max(0, ...columns.map((c) => c.length));
  const quote = (s) => (/[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s);
  const lines = [headers.map(quote).join(',')];
  for (let i = 0; i < n; i++) lines.push(columns.map((c) => fmt(c[i])).join(','));
  return lines.join('\n') + '\n';
}

const tag = (k) => (k === 0 ? 'with' : 'without');

/** Time series: hook load, WOB and every probe, with and without oscillators. */
export function timeSeriesCsv(withRun, withoutRun) {
  const headers = ['time_s'];
  const cols = [withRun.time_s];
  [withRun, withoutRun].forEach((r, k) => {
    headers.push(`hook_load_n_${tag(k)}`, `wob_n_${tag(k)}`);
    cols.push(r.hook_load_n, r.wob_n);
    for (const p of r.probes) {
      const at = `at_${p.md_m}m_${tag(k)}`;
      headers.push(`displacement_m_${at}`, `velocity_m_s_${at}`, `friction_coefficient_${at}`, `axial_force_n_${at}`);
      cols.push(p.displacement_m, p.velocity_m_s, p.friction_coefficient, p.axial_force_n);
    }
  });
  return toCsv(headers, cols);
}

const ALONG = ['mean_friction_n_per_m', 'mean_contact_n_per_m', 'avg_friction_coefficient', 'axial_force_min_n', 'axial_force_max_n', 'static_axial_force_n', 'static_contact_n_per_m'];

/** Along-the-string results and every snapshot, with and without oscillators. */
export function alongStringCsv(withRun, withoutRun) {
  const headers = ['md_m'];
  const cols = [withRun.md_m];
  [withRun, withoutRun].forEach((r, k) => {
    for (const key of ALONG) {
      headers.push(`${key}_${tag(k)}`);
      cols.push(r[key]);
    }
    for (const s of r.snapshots) {
      const at = `at_${s.time_s}s_${tag(k)}`;
      headers.push(`axial_force_n_${at}`, `contact_force_n_per_m_${at}`, `displacement_m_${at}`, `velocity_m_s_${at}`, `friction_coefficient_${at}`);
      cols.push(s.axial_force_n, s.contact_force_n_per_m, s.displacement_m, s.velocity_m_s, s.friction_coefficient);
    }
  });
  return toCsv(headers, cols);
}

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
  const s = String(name || 'slidelab').toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-+|-+$/g, '');
  return (s || 'slidelab').slice(0, 60);
}
