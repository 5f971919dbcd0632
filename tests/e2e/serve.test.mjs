// The dev server (scripts/serve.mjs) without a browser: directory redirects stay on this host.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from '../../scripts/serve.mjs';

test('directory redirects are same-origin paths, never protocol-relative', async () => {
  const srv = await startServer({ port: 0, quiet: true });
  try {
    for (const [path, expected] of [['//js', '/js/'], ['/js', '/js/'], ['///js', '/js/'], ['/pkg', '/pkg/']]) {
      const res = await fetch(`http://127.0.0.1:${srv.port}${path}`, { redirect: 'manual' });
      if (path === '/pkg' && res.status === 404) continue; // pkg/ not built in this checkout
      assert.equal(res.status, 301, path);
      const location = res.headers.get('location');
      assert.equal(location, expected, path);
      assert.ok(!location.startsWith('//'), `${path} → ${location}`);
    }
  } finally {
    await srv.close();
  }
});
