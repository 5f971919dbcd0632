#!/usr/bin/env node
// Static server for the demo page (plain Node, no dependencies).
//   www/ at /   and   pkg/ at /pkg/   on 127.0.0.1.
// Port: --port N, else $PORT, else 8080 (0 = any free port). Prints the URL once listening.
// Exported `startServer` is reused by the browser tests (tests/e2e/helpers.mjs).
import { createServer } from 'node:http';
import { stat, readFile } from 'node:fs/promises';
import { extname, join, resolve, sep } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const ROOT = resolve(fileURLToPath(new URL('..', import.meta.url)));

export const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.txt': 'text/plain; charset=utf-8',
  '.ts': 'text/plain; charset=utf-8',
  '.md': 'text/plain; charset=utf-8',
  '.ico': 'image/x-icon',
};

/** Maps a URL path to a file under www/ or pkg/, or null if it escapes them or is malformed. */
function resolvePath(urlPath, dirs) {
  let decoded;
  try {
    decoded = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  if (decoded.includes('\0') || decoded.includes('\\')) return null;
  let base = dirs.www;
  let rest = decoded;
  if (decoded === '/pkg' || decoded.startsWith('/pkg/')) {
    base = dirs.pkg;
    rest = decoded.slice('/pkg'.length);
  }
  const segments = rest.split('/').filter((s) => s !== '' && s !== '.');
  if (segments.some((s) => s === '..')) return null;
  const file = resolve(base, ...segments);
  if (file !== base && !file.startsWith(base + sep)) return null;
  return file;
}

/**
 * Starts the server. Resolves to `{ server, port, url, close() }` once listening.
 * @param {{port?: number, host?: string, www?: string, pkg?: string, quiet?: boolean}} [opts]
 */
export function startServer(opts = {}) {
  const host = opts.host ?? '127.0.0.1';
  const dirs = { www: resolve(opts.www ?? join(ROOT, 'www')), pkg: resolve(opts.pkg ?? join(ROOT, 'pkg')) };
  const server = createServer(async (req, res) => {
    const send = (status, body, type = 'text/plain; charset=utf-8') => {
      res.writeHead(status, { 'Content-Type': type, 'Cache-Control': 'no-store', 'X-Content-Type-Options': 'nosniff' });
      res.end(req.method === 'HEAD' ? undefined : body);
    };
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(405, 'method not allowed\n');
    const urlPath = (req.url ?? '/').split('?')[0].split('#')[0];
    let file = resolvePath(urlPath, dirs);
    if (!file) return send(400, 'bad path\n');
    try {
      let st = await stat(file);
      if (st.isDirectory()) {
        if (!urlPath.endsWith('/')) {
          // Rebuilt from the segments: `//js` + `/` would be `//js/`, a protocol-relative URL
          // that sends the browser to the host `js`.
          const segments = urlPath.split('/').filter((s) => s !== '');
          res.writeHead(301, { Location: `/${segments.join('/')}/` });
          return res.end();
        }
        file = join(file, 'index.html');
        st = await stat(file);
      }
      if (!st.isFile()) return send(404, 'not found\n');
      const body = await readFile(file);
      const type = MIME[extname(file).toLowerCase()] ?? 'application/octet-stream';
      send(200, body, type);
    } catch {
      send(404, 'not found\n');
    }
  });
  return new Promise((resolveStart, rejectStart) => {
    server.once('error', rejectStart);
    server.listen(opts.port ?? 0, host, () => {
      const { port } = server.address();
      const url = `http://${host}:${port}/`;
      resolveStart({ server, port, url, close: () => new Promise((r) => server.close(() => r())) });
    });
  });
}

function parsePort(argv, env) {
  const i = argv.indexOf('--port');
  const eq = argv.find((a) => a.startsWith('--port='));
  const raw = i >= 0 ? argv[i + 1] : eq ? eq.slice('--port='.length) : env.PORT ?? '8080';
  const port = Number(raw);
  if (!Number.isInteger(port) || port < 0 || port > 65535) {
    throw new Error(`invalid port ${JSON.stringify(raw)} (from --port or PORT): expected 0–65535`);
  }
  return port;
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  let port;
  try {
    port = parsePort(process.argv.slice(2), process.env);
  } catch (e) {
    console.error(`serve: ${e.message}`);
    process.exit(2);
  }
  startServer({ port }).then(
    ({ url }) => {
      console.error('serving www/ at / and pkg/ at /pkg/ (Ctrl-C to stop)');
      console.log(url);
    },
    (e) => {
      console.error(`serve: cannot listen on 127.0.0.1:${port}: ${e.message}`);
      process.exit(1);
    },
  );
}
