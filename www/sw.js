// SlideLab's service worker: after the first visit the page, its scripts, the workers and the
// WebAssembly come from a cache of this build, so the page works offline. The build writes the
// build's version (a hash of dist's files) and the list of files below; a new build is a new
// cache, installed whole beside the old one and used from the next visit on, so files of two
// builds never mix. Old caches are deleted when the new one takes over.
const VERSION = '__SLIDELAB_BUILD_VERSION__';
const FILES = ['__SLIDELAB_BUILD_FILES__'];
const PREFIX = 'slidelab-';
const CACHE = `${PREFIX}${VERSION}`;

self.addEventListener('install', (event) => {
  event.waitUntil(
    (async () => {
      const cache = await caches.open(CACHE);
      // Straight from the server, never from the HTTP cache, so that every file is this build's.
      await cache.addAll(FILES.map((f) => new Request(f, { cache: 'reload' })));
    })(),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    (async () => {
      for (const name of await caches.keys()) {
        if (name.startsWith(PREFIX) && name !== CACHE) await caches.delete(name);
      }
      await self.clients.claim();
    })(),
  );
});

// The page asks for this when the person chooses to use a waiting update now.
self.addEventListener('message', (event) => {
  if (event.data === 'slidelab:activate-update') self.skipWaiting();
  if (event.data === 'slidelab:version') event.source?.postMessage({ slidelabVersion: VERSION });
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET' || new URL(req.url).origin !== self.location.origin) return;
  event.respondWith(
    (async () => {
      const cache = await caches.open(CACHE);
      // Every address of the page itself (?embed=1, ?fault=…) is the one index.html.
      const page = req.mode === 'navigate' && /\/(index\.html)?$/.test(new URL(req.url).pathname);
      const hit = page ? await cache.match('index.html') : await cache.match(req);
      return hit ?? fetch(req);
    })(),
  );
});
