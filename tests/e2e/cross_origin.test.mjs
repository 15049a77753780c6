// A web page of another origin, open in the laptop's browser, tries to act as the laptop's
// admin: a no-cors text/plain POST (no preflight), a CORS JSON POST, a text/plain form and a
// beacon, all at the loopback listener. None may create a session (issue 13, point 2). Then the
// gateway's own pages load under its Content-Security-Policy without a single violation.
// Only the gateway runs (no services needed). Domain 185.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import * as h from './harness.mjs';
import { withSystem } from './scenario.mjs';

const DOMAIN = 185;

function attackerPage(target) {
  const session = JSON.stringify({ name: 'evil', centreOnFirstAgent: true, cellSizeM: 10, widthCells: 5, heightCells: 5 });
  return `<!doctype html><meta charset="utf-8"><title>attacking</title>
<iframe name="sink" hidden></iframe>
<form id="f" method="POST" enctype="text/plain" target="sink" action="${target}/api/v1/sessions">
  <input name='${session.slice(0, -1)}, "x": "' value='"}'>
</form>
<script>
const body = ${JSON.stringify(session)};
const attempts = [
  fetch('${target}/api/v1/sessions', { method: 'POST', mode: 'no-cors', headers: { 'Content-Type': 'text/plain' }, body }),
  fetch('${target}/api/v1/sessions', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body }),
  fetch('${target}/api/v1/sessions', { method: 'POST', mode: 'no-cors', body: new Blob([body]) }),
  new Promise((resolve) => resolve(navigator.sendBeacon('${target}/api/v1/sessions', body))),
  new Promise((resolve) => { document.querySelector('iframe').onload = resolve; document.getElementById('f').submit(); }),
];
Promise.allSettled(attempts).then((r) => { window.outcomes = r.map((x) => x.status); document.title = 'done'; });
</script>`;
}

test('a page of another origin cannot create a session; the gateway pages pass their CSP', { timeout: 120000 }, async () => {
  await withSystem('cross_origin', { domain: DOMAIN, services: false }, async ({ gateway, base, browser, atEnd }) => {
    const before = await h.api(base, 'GET', '/api/v1/sessions');
    assert.equal(before.status, 200);
    assert.equal(before.body.sessions?.length ?? 0, 0);

    // The attacker's site: another origin (a name of its own, as a real site would have).
    const attacker = http.createServer((req, res) => {
      res.writeHead(200, { 'Content-Type': 'text/html; charset=utf-8' });
      res.end(attackerPage(base));
    });
    atEnd(() => attacker.close());
    await new Promise((resolve) => attacker.listen(0, '127.0.0.1', resolve));
    const attackerUrl = `http://${h.INSECURE_HOST}:${attacker.address().port}/`;

    const page = await (await browser.newContext()).newPage();
    await page.goto(attackerUrl);
    await page.waitForFunction(() => document.title === 'done', null, { timeout: 30000 });
    // Every attempt reached the gateway (or was stopped by the browser) before this point.
    const after = await h.api(base, 'GET', '/api/v1/sessions');
    assert.equal(after.status, 200);
    assert.deepEqual(after.body.sessions ?? [], [], `a foreign page created a session: ${JSON.stringify(after.body)}`);
    await page.context().close();

    // The gateway's own pages: the dashboard (loopback) and the phone page (HTTPS) run their
    // scripts under the CSP without any violation.
    // Each page's script shows it ran: the dashboard's health pill is filled in from /healthz,
    // the phone page without a join link shows its welcome screen.
    const pages = [
      [h.dashboardUrl(base), () => !/…/.test(document.getElementById('health').textContent)],
      [`https://127.0.0.1:${gateway.httpsPort}/app/`, () => !document.getElementById('welcome').hidden],
    ];
    for (const [url, ready] of pages) {
      const context = await browser.newContext({ ignoreHTTPSErrors: true });
      const p = await context.newPage();
      const violations = [];
      p.on('console', (m) => { if (/Content Security Policy/i.test(m.text())) violations.push(m.text()); });
      await p.addInitScript(() => {
        document.addEventListener('securitypolicyviolation', (e) => {
          console.error(`Content Security Policy violation: ${e.violatedDirective} ${e.blockedURI}`);
        });
      });
      const response = await p.goto(url);
      assert.match(response.headers()['content-security-policy'] ?? '', /frame-ancestors 'none'/);
      await p.waitForFunction(ready, null, { timeout: 30000 });
      assert.deepEqual(violations, [], `CSP violations on ${url}`);
      await context.close();
    }
  });
});
