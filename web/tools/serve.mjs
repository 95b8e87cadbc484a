#!/usr/bin/env node
// A static file server for the viewer, on 127.0.0.1 only:
//   node web/tools/serve.mjs DIST [PORT]
// serves DIST at /, the conformance suite at /conformance/, the bundled samples at /samples/
// and build/web/work (streams the scripts encode) at /work/. startServer() is the same for the tests and the benchmark.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { sourceRoot } from './dist.mjs';

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript', '.cjs': 'text/javascript',
  '.css': 'text/css', '.json': 'application/json', '.wasm': 'application/wasm', '.png': 'image/png',
  '.svg': 'image/svg+xml', '.obj': 'text/plain', '.d3dmc': 'application/octet-stream', '.md5': 'text/plain',
};

export const workDir = path.join(sourceRoot, 'build/web/work');

// Resolves to { server, url } once listening; port 0 picks a free port. extraRoots: more
// [prefix, folder] pairs, such as ['/shared/', the shared sequences].
export function startServer(dist, port = 0, extraRoots = []) {
  const roots = [...extraRoots, ['/conformance/', path.join(sourceRoot, 'conformance')], ['/samples/', path.join(sourceRoot, 'samples')],
                 ['/work/', workDir], ['/', path.resolve(dist)]];
  const server = http.createServer((request, response) => {
    const url = new URL(request.url, 'http://localhost');
    let pathname;
    try {
      pathname = decodeURIComponent(url.pathname);
    } catch {
      pathname = '';
    }
    const [prefix, root] = roots.find(([p]) => pathname.startsWith(p));
    let file = path.join(root, pathname.slice(prefix.length));
    if (!file.startsWith(root) || pathname.includes('\0')) {
      response.writeHead(403).end('forbidden');
      return;
    }
    if (pathname.endsWith('/')) file = path.join(file, 'index.html');
    fs.stat(file, (error, stat) => {
      if (error || !stat.isFile()) {
        response.writeHead(404, { 'content-type': 'text/plain' }).end(`not found: ${pathname}`);
        return;
      }
      response.writeHead(200, {
        'content-type': TYPES[path.extname(file)] || 'application/octet-stream',
        'content-length': stat.size,
        'cache-control': 'no-cache',
      });
      fs.createReadStream(file).pipe(response);
    });
  });
  return new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(port, '127.0.0.1', () => resolve({ server, url: `http://127.0.0.1:${server.address().port}/` }));
  });
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const dist = process.argv[2];
  const port = Number(process.argv[3] || 8013);
  if (!dist || !fs.existsSync(path.join(dist, 'index.html'))) {
    console.error(`serve.mjs: ${dist || '(no folder)'} has no index.html: build first (scripts/web.sh build)`);
    process.exit(2);
  }
  startServer(dist, port).then(({ url }) => {
    console.log(`The viewer: ${url}   (a conformance stream: ${url}?stream=conformance/streams/BASIC_A_1/stream.d3dmc)`);
    console.log('Ctrl-C stops the server.');
  }, (error) => {
    console.error(`serve.mjs: cannot listen on port ${port}: ${error.message}`);
    process.exit(1);
  });
}
