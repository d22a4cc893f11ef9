// Offline use after the first visit: registers the service worker (sw.js) and says in a small
// status line when the page runs offline and when an update is waiting. Imported where the
// page starts; does nothing where the browser has no service workers (or on file://).

const LINE_ID = 'offline-status';

function line() {
  let p = document.getElementById(LINE_ID);
  if (!p) {
    p = document.createElement('p');
    p.id = LINE_ID;
    p.className = 'offline-status';
    p.setAttribute('role', 'status');
    p.hidden = true;
    document.body.append(p);
  }
  return p;
}

let waiting = null;

/** Write the line from the current state: offline, an update waiting, or nothing. */
function show() {
  const p = line();
  p.replaceChildren();
  const parts = [];
  if (!navigator.onLine) parts.push('Offline: SlideLab runs from the copy saved in this browser.');
  if (waiting) parts.push('An update of SlideLab is ready; it is used from the next visit.');
  p.hidden = parts.length === 0;
  p.dataset.offline = String(!navigator.onLine);
  p.dataset.update = String(Boolean(waiting));
  p.append(parts.join(' '));
  if (waiting) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = 'Use it now';
    b.addEventListener('click', () => {
      navigator.serviceWorker.addEventListener('controllerchange', () => location.reload(), { once: true });
      waiting.postMessage('slidelab:activate-update');
    });
    p.append(' ', b);
  }
}

function watch(reg) {
  const note = (w) => {
    // A worker installed while another controls the page is an update of it.
    if (w && navigator.serviceWorker.controller) {
      waiting = w;
      show();
    }
  };
  if (reg.waiting) note(reg.waiting);
  reg.addEventListener('updatefound', () => {
    const w = reg.installing;
    w?.addEventListener('statechange', () => {
      if (w.state === 'installed') note(w);
    });
  });
}

export async function startOffline() {
  if (!('serviceWorker' in navigator) || !window.isSecureContext) return;
  window.addEventListener('online', show);
  window.addEventListener('offline', show);
  show();
  try {
    watch(await navigator.serviceWorker.register('./sw.js', { scope: './' }));
  } catch (e) {
    // Offline use is a convenience: the page works without it.
    console.warn(`SlideLab: offline use is not available (${e.message})`);
  }
}

if (document.readyState === 'loading') {
  document.addEventListener('DOMContentLoaded', startOffline, { once: true });
} else {
  startOffline();
}
