// axe-core (WCAG 2.1 A and AA rules, contrast included) on the pages people use in the field:
// the phone's join screen and field screen with a map, the dashboard's new-session form and a
// running session. No serious or critical violation may remain. Domain 184.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';
import { openDashboard, withSystem } from './scenario.mjs';

const DOMAIN = 184;
const ORIGIN = { latDeg: 48.1374, lonDeg: 11.5755 };
const at = (eastM, northM) => h.fromLocal(ORIGIN, { eastM, northM });

test('axe-core finds no serious or critical violation on the phone page and the dashboard', { timeout: 150000 }, async (t) => {
  await withSystem('a11y', { domain: DOMAIN }, async ({ gateway, browser }) => {
    const check = async (page, what) => {
      const found = await h.seriousA11yViolations(page);
      t.diagnostic(`${what}: ${found.length} serious or critical`);
      assert.deepEqual(found, [], what);
    };

    const { page: dashboard } = await openDashboard(browser, gateway.base, { viewport: { width: 1366, height: 768 } });
    await dashboard.waitForSelector('#create:not([hidden])');
    await check(dashboard, 'dashboard, new session form');

    const created = await h.api(gateway.base, 'POST', '/api/v1/sessions', {
      name: 'e2e a11y', variable: 'vwc', unit: 'm3/m3', valueMin: 0, valueMax: 0.7,
      grid: { originLatDeg: ORIGIN.latDeg, originLonDeg: ORIGIN.lonDeg, cellSizeM: 10, widthCells: 10, heightCells: 10 },
    });
    assert.equal(created.status, 201);
    const sessionId = created.body.session.sessionId;
    const joinHash = new URL(created.body.joinUrl).hash;

    const phone = await h.newPhone(browser, { position: at(25, 25) });
    await phone.setHeading(30);
    await phone.page.goto(`${gateway.base}/app/${joinHash}`);
    await phone.page.waitForSelector('#join:not([hidden])');
    await check(phone.page, 'phone, join screen');
    await phone.page.fill('#join-name', 'Eva');
    await phone.page.click('#join-button');
    await phone.page.waitForSelector('#field:not([hidden])');
    for (const [e, n, v] of [[25, 25, '0.2'], [55, 35, '0.3'], [75, 80, '0.25']]) {
      await phone.moveTo(at(e, n));
      await h.typeReading(phone.page, v);
    }
    await h.waitFor('a kriged map', async () => {
      const m = await h.api(gateway.base, 'GET', `/api/v1/sessions/${sessionId}/map`);
      return m.status === 200 && !m.body.provisional;
    }, { timeoutMs: 60000 });
    await phone.page.waitForFunction(() => Number(document.getElementById('map').dataset.mapVersion) > 0);
    await check(phone.page, 'phone, field screen with the map');

    await dashboard.goto(h.dashboardUrl(gateway.base, { session: sessionId }));
    await dashboard.reload();  // a new page load, as when the laptop opens the dashboard
    await dashboard.waitForFunction(() => Number(document.getElementById('map').dataset.mapVersion) > 0);
    await dashboard.waitForFunction(() => document.querySelectorAll('#agents tbody tr').length === 1);
    await check(dashboard, 'dashboard, running session');
    // The map is above the fold on a 1366 × 768 laptop.
    const box = await dashboard.locator('#map').boundingBox();
    assert.ok(box.y >= 0 && box.y + box.height <= 768, `the map spans ${box.y}–${box.y + box.height} px of 768`);
    // The phone's chips keep to one line at 360 px.
    await phone.page.setViewportSize({ width: 360, height: 740 });
    await phone.moveTo(at(25, 25));
    const chips = await phone.page.$$eval('#statusbar .chip', (els) => els.map((e) => ({ h: e.getBoundingClientRect().height, text: e.textContent, sw: e.scrollWidth, cw: e.clientWidth })));
    for (const c of chips) {
      assert.ok(c.h < 40, `chip "${c.text}" is one line (${c.h} px)`);
      assert.ok(c.sw <= c.cw, `chip "${c.text}" is not cut (${c.sw} > ${c.cw})`);
    }
  });
});
