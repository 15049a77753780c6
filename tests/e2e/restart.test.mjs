// A dashboard left open across a restart of the laptop's gateway, the way `bionic up` restarts
// it: the same data folder and ports, a new laptop key. The open page must not pretend to be
// offline under a header saying "gateway ok": it says the gateway restarted with a new key and
// what to do. Opening the newly printed link in the same tab (only the fragment changes, the
// page is not loaded again) brings it back: its map and people update again. The page runs in
// a German browser, and its numbers and dates read the German way. Needs @axe-core/playwright.
// Domain 186.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';
import { openDashboard, withSystem } from './scenario.mjs';

const DOMAIN = 186;
const ORIGIN = { latDeg: 40.7636, lonDeg: -74.1721 };
const CELL_M = 10;
const at = (col, row) => h.fromLocal(ORIGIN, { eastM: (col + 0.5) * CELL_M, northM: (row + 0.5) * CELL_M });

test('a dashboard open across a gateway restart with a new key recovers when the new link is opened in the same tab', { timeout: 200000 }, async (t) => {
  await withSystem('restart', { domain: DOMAIN }, async (system) => {
    let { gateway } = system;
    const { base, browser } = system;

    // --- A session with two people, through the API -----------------------------------------
    const created = await h.api(base, 'POST', '/api/v1/sessions', {
      name: 'e2e restart',
      grid: { originLatDeg: ORIGIN.latDeg, originLonDeg: ORIGIN.lonDeg, cellSizeM: CELL_M, widthCells: 8, heightCells: 8 },
    });
    assert.equal(created.status, 201, JSON.stringify(created.body));
    const sessionId = created.body.session.sessionId;
    const { joinToken } = created.body;
    const people = {};
    for (const [name, cell] of [['Ana', [1, 1]], ['Ben', [6, 6]]]) {
      const joined = await h.api(base, 'POST', `/api/v1/sessions/${sessionId}/agents`, { displayName: name }, joinToken);
      assert.equal(joined.status, 201, JSON.stringify(joined.body));
      people[name] = { ...joined.body, readings: 0 };
      const p = at(...cell);
      const state = await h.api(base, 'POST', `/api/v1/sessions/${sessionId}/agents/${joined.body.agentId}/state`,
        { fix: { latDeg: p.latDeg, lonDeg: p.lonDeg, accuracyM: 3 }, stampUnixMs: String(Date.now()) }, joined.body.agentToken);
      assert.equal(state.status, 200, JSON.stringify(state.body));
    }
    let readings = 0;
    const read = async (name, [col, row], value) => {
      const p = at(col, row);
      const now = Date.now();
      const r = await h.api(base, 'POST', `/api/v1/sessions/${sessionId}/measurements`, {
        readingId: `${name}-${++readings}`, takenUnixMs: String(now), sentUnixMs: String(now),
        fix: { latDeg: p.latDeg, lonDeg: p.lonDeg, accuracyM: 3 }, value, source: 'manual',
      }, people[name].agentToken);
      assert.equal(r.status, 201, JSON.stringify(r.body));
      people[name].readings += 1;
    };
    const mapOf = (count) => h.waitFor(`the map of ${count} readings`, async () => {
      const m = await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/map`);
      return m.status === 200 && Number(m.body.measurementCount) >= count ? Number(m.body.version) : null;
    }, { timeoutMs: 60000 });
    await read('Ana', [1, 1], 0.31);
    await read('Ana', [2, 4], 0.24);
    await read('Ben', [6, 6], 0.35);
    const firstVersion = await mapOf(3);

    // An ended session, for the dashboard's list of them.
    const old = await h.api(base, 'POST', '/api/v1/sessions', { name: 'e2e restart, yesterday', cellSizeM: CELL_M, widthCells: 5, heightCells: 5, centreOnFirstAgent: true });
    assert.equal(old.status, 201, JSON.stringify(old.body));
    assert.equal((await h.api(base, 'POST', `/api/v1/sessions/${old.body.session.sessionId}/end`, {})).status, 200);

    // --- The dashboard, in German ------------------------------------------------------------
    const { page: dashboard, errors: dashboardErrors } = await openDashboard(browser, base, { viewport: { width: 1366, height: 900 }, locale: 'de-DE' }, { session: sessionId });
    const mapShown = (version) => dashboard.waitForFunction((v) => Number(document.getElementById('map').dataset.mapVersion) >= v, version, { timeout: 30000 });
    const readingsOf = (name) => dashboard.evaluate((n) => {
      const tr = [...document.getElementById('agents').tBodies[0].rows].find((r) => r.cells[0].textContent.includes(n));
      return tr ? Number(tr.cells[5].textContent) : -1;
    }, name);
    const peopleShow = (what) => h.waitFor(`the people table to show ${what}`, async () =>
      (await readingsOf('Ana')) === people.Ana.readings && (await readingsOf('Ben')) === people.Ben.readings);
    await mapShown(firstVersion);
    await peopleShow('three readings');
    await dashboard.waitForFunction(() => document.getElementById('link').textContent === 'live');
    assert.equal(dashboard.url(), `${base}/#session=${sessionId}`, 'the key is not left in the address bar');

    // Numbers and dates as a German browser writes them: a decimal comma, day.month.year.
    const german = await dashboard.evaluate(() => ({
      lang: navigator.language,
      values: [...document.getElementById('readings').tBodies[0].rows].map((tr) => tr.cells[4].textContent),
      legend: [document.getElementById('legend-lo').textContent, document.getElementById('legend-hi').textContent],
      ended: [...document.getElementById('ended-list').tBodies[0].rows].map((tr) => [tr.cells[0].textContent, tr.cells[1].textContent, tr.cells[2].textContent]),
    }));
    t.diagnostic(JSON.stringify(german));
    assert.equal(german.lang, 'de-DE');
    assert.deepEqual([...german.values].sort(), ['0,240', '0,310', '0,350']);
    assert.ok(german.legend.every((l) => /^\d+,\d+ m³\/m³$/.test(l)), `the legend in German: ${german.legend}`);
    assert.equal(german.ended.length, 1);
    assert.equal(german.ended[0][0], 'e2e restart, yesterday');
    for (const date of german.ended[0].slice(1)) assert.match(date, /^\d{2}\.\d{2}\.\d{2}, \d{2}:\d{2}$/);
    await h.shot(dashboard, 'restart-before');

    // --- `bionic up` again: the same folder and ports, a new laptop key ----------------------
    await dashboard.evaluate(() => { window.bionicSameDocument = true; });
    const oldKey = gateway.laptopKey;
    gateway = system.track(await h.restartGateway(gateway, { newLaptopKey: true }));
    assert.notEqual(gateway.laptopKey, oldKey, 'a new laptop key');
    await h.waitHealthy(base);

    // The page says what happened and what to do; nothing says "offline", "ok" or "unknown token".
    await dashboard.waitForFunction(() => !document.getElementById('key-refused').hidden, undefined, { timeout: 30000 });
    await dashboard.waitForFunction(() => document.getElementById('health').textContent !== 'gateway unreachable');
    const refused = await dashboard.evaluate(() => ({
      banner: document.getElementById('key-refused').textContent,
      health: document.getElementById('health').textContent,
      badge: document.getElementById('link').textContent,
      text: document.body.innerText,
    }));
    t.diagnostic(`while refused: ${refused.health} · ${refused.badge}`);
    assert.match(refused.banner, /restarted/);
    assert.match(refused.banner, /`bionic up` printed last/);
    assert.match(refused.health, /restarted/);
    assert.doesNotMatch(refused.health, /\bok\b/);
    assert.equal(refused.badge, 'new key needed');
    assert.doesNotMatch(refused.text, /unknown token/i);
    assert.doesNotMatch(refused.text, /\boffline\b/i);
    await h.shot(dashboard, 'restart-refused');
    // The banner, the list of ended sessions and a delete's confirmation pass axe-core.
    await dashboard.click('#ended-list [data-action=delete]');
    await dashboard.waitForSelector('#ended-list .confirm-row');
    assert.deepEqual(await h.seriousA11yViolations(dashboard), []);
    await dashboard.keyboard.press('Escape');
    await dashboard.waitForFunction(() => !document.querySelector('#ended-list .confirm-row'));

    // The phones carry on meanwhile (their tokens outlive the restart).
    await read('Ben', [5, 2], 0.28);
    const duringVersion = await mapOf(4);

    // --- The newly printed link, opened in the same tab ---------------------------------------
    await dashboard.goto(h.dashboardUrl(base));
    assert.equal(await dashboard.evaluate(() => window.bionicSameDocument), true, 'the page was not loaded again');
    await dashboard.waitForFunction(() => document.getElementById('key-refused').hidden, undefined, { timeout: 30000 });
    await mapShown(duringVersion);
    await peopleShow('the reading taken during the restart');
    await dashboard.waitForFunction(() => document.getElementById('link').textContent === 'live', undefined, { timeout: 30000 });
    await dashboard.waitForFunction(() => document.getElementById('health').textContent === 'gateway ok', undefined, { timeout: 30000 });
    assert.equal(dashboard.url(), `${base}/#session=${sessionId}`, 'the same session, and no key in the address bar');
    assert.equal(await dashboard.evaluate(() => sessionStorage.getItem('bionic.dashboard.adminToken')), gateway.laptopKey);

    // Live again: a new reading reaches the map and the people table through the stream.
    await read('Ana', [3, 6], 0.22);
    const afterVersion = await mapOf(5);
    await mapShown(afterVersion);
    await peopleShow('the reading taken after the new link');
    await dashboard.waitForFunction(() => document.getElementById('readings').tBodies[0].rows.length === 5);
    await h.shot(dashboard, 'restart-after');

    // The ended session, deleted with the new key: asked first, then gone from the gateway
    // and from the list.
    const oldId = old.body.session.sessionId;
    await dashboard.click(`#ended-list tr[data-session-id="${oldId}"] [data-action=delete]`);
    await dashboard.click('#ended-list [data-action=delete-yes]');
    await dashboard.waitForFunction((id) => !document.querySelector(`#ended-list tr[data-session-id="${id}"]`), oldId, { timeout: 30000 });
    assert.equal((await h.api(base, 'GET', `/api/v1/sessions/${oldId}`)).status, 404, 'deleted on the gateway');
    assert.deepEqual(dashboardErrors, []);
  });
});
