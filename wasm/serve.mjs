// A small static server for the demo page: serves wasm/www on 127.0.0.1 only.
//
//   node wasm/serve.mjs [PORT]     (default 8000; 0 picks a free port)
//
// Prints `serving http://127.0.0.1:PORT/` once listening. Build the module first
// with `bash wasm/build.sh`.

import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize, sep, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), 'www');
const types = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.wasm': 'application/wasm',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.ico': 'image/x-icon',
};

export function serve(port = 8000) {
  const server = createServer(async (req, res) => {
    let path;
    try {
      path = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    } catch {
      res.writeHead(400).end('bad request');
      return;
    }
    if (path.endsWith('/')) path += 'index.html';
    const file = normalize(join(root, path));
    if (file !== root && !file.startsWith(root + sep)) {
      res.writeHead(403).end('forbidden');
      return;
    }
    try {
      const body = await readFile(file);
      res.writeHead(200, {
        'content-type': types[extname(file)] ?? 'application/octet-stream',
        'cache-control': 'no-store',
      });
      res.end(body);
    } catch {
      const hint = file.endsWith('.wasm') ? ' (build it: bash wasm/build.sh)' : '';
      res.writeHead(404, { 'content-type': 'text/plain' }).end(`not found: ${path}${hint}`);
    }
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => resolve(server));
  });
}

if (process.argv[1] && fileURLToPath(import.meta.url) === normalize(process.argv[1])) {
  const arg = process.argv[2] ?? '8000';
  const port = Number(arg);
  if (!Number.isInteger(port) || port < 0 || port > 65535) {
    console.error(`error: port = ${arg} is out of range: allowed an integer 0 to 65535`);
    process.exit(2);
  }
  try {
    const server = await serve(port);
    console.log(`serving http://127.0.0.1:${server.address().port}/`);
  } catch (e) {
    console.error(`error: cannot listen on 127.0.0.1:${port}: ${e.message}`);
    process.exit(1);
  }
}
