// The laptop goes away while a phone takes readings: they wait in the phone's outbox (which
// survives a reload), the gateway comes back on the same data directory, and every reading is
// stored exactly once, also when the phone never heard the answer to a reading that was
// stored. Readings are typed by hand (no Bluetooth: the manual path). The session is centred
// on the phone's first fix.
//
// Then a walk through a 90 s outage: a person follows the arrow and reads wherever it leads,
// and it never leads back, nor into the pond; every reading arrives once the laptop is back.
// The page's clock is Playwright's, moved on 10 s after each reading, so the outage lasts 90 s
// for the page without the test waiting for them. The session then ends, and the next one's
// join link opened in the same tab joins it. Domain 181, one scenario after the other.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { promisify } from 'node:util';
import * as h from './harness.mjs';
import { withSystem } from './scenario.mjs';

const DOMAIN = 181;
const START = { latDeg: 52.2297, lonDeg: 21.0122 };
const run = promisify(execFile);

// The readingId of a stored reading as the API lists it (docs/api.md: the phone's own id).
const storedId = (r) => r.readingId;

test('readings taken while the gateway is down are stored exactly once after it returns', { timeout: 150000 }, async (t) => {
  await withSystem('offline', { domain: DOMAIN }, async (system) => {
    const { store, dataDir, base, browser } = system;
    let { gateway } = system;
    const { httpPort, httpsPort } = gateway;
    const created = await h.api(base, 'POST', '/api/v1/sessions', {
      name: 'e2e offline', variable: 'vwc', unit: 'm3/m3', valueMin: 0, valueMax: 0.7,
      centreOnFirstAgent: true, cellSizeM: 10, widthCells: 6, heightCells: 6, maxGpsAccuracyM: 25,
    });
    assert.equal(created.status, 201, JSON.stringify(created.body));
    const sessionId = created.body.session.sessionId;
    assert.equal(Boolean(created.body.session.gridDefined), false);
    const joinHash = new URL(created.body.joinUrl).hash;

    const phone = await h.newPhone(browser, { position: START });
    await phone.setHeading(45);
    const agent = await h.joinPhone(phone, base, joinHash, 'Carla');
    const { page } = phone;

    // The first fix places the grid around the phone.
    await page.waitForFunction(() => !document.getElementById('btn-manual').disabled);
    const session = (await h.api(base, 'GET', `/api/v1/sessions/${sessionId}`)).body;
    assert.equal(session.gridDefined, true);
    const centre = h.toLocal(START, h.fromLocal({ latDeg: session.grid.originLatDeg, lonDeg: session.grid.originLonDeg }, { eastM: 30, northM: 30 }));
    assert.ok(Math.hypot(centre.eastM, centre.northM) < 0.05, `grid centred on the first fix (off by ${JSON.stringify(centre)})`);
    assert.equal(await page.textContent('#btn-sensor'), 'No Bluetooth', 'headless Chromium has no Web Bluetooth');

    const typed = [];
    async function typeReading(value) {
      await page.click('#btn-manual');
      await page.waitForSelector('#manual[open]');
      await page.fill('#manual-value', value);
      await page.click('#manual-save');
      await page.waitForFunction(() => !document.getElementById('manual').open);
      // The new reading is the one id the outbox knows that was not typed before (it may
      // already be sent, or refused, by now).
      const view = await h.phoneView(page);
      const ids = [...view.pending, ...view.rejected, ...view.sent].map((i) => i.readingId).filter((id) => !typed.includes(id));
      assert.equal(ids.length, 1, `one new reading in the outbox: ${ids}`);
      typed.push(ids[0]);
      return ids[0];
    }

    // A value that is not a number is refused in the dialog; a comma decimal is accepted.
    await page.click('#btn-manual');
    await page.fill('#manual-value', 'abc');
    await page.click('#manual-save');
    assert.match(await page.textContent('#manual-error'), /is not a number/);
    await page.fill('#manual-value', '0.9');
    await page.click('#manual-save');
    assert.match(await page.textContent('#manual-error'), /between 0 and 0\.7/);
    await page.click('#manual-cancel');

    const r1 = await typeReading('0,25');
    await h.waitFor('R1 acknowledged', async () => (await h.phoneView(page)).sent.some((s) => s.readingId === r1));

    // --- The laptop stops ------------------------------------------------------------------
    await gateway.stop();
    t.diagnostic('gateway stopped');
    await page.waitForFunction(() => document.getElementById('st-link').textContent === 'Offline');
    const r2 = await typeReading('0.30');
    const r3 = await typeReading('0.35');
    await h.waitFor('R2 tried and failed', async () => {
      const v = await h.phoneView(page);
      return v.pending.find((i) => i.readingId === r2)?.attempts >= 1;
    });
    let view = await h.phoneView(page);
    assert.deepEqual(view.pending.map((i) => i.readingId), [r2, r3]);
    assert.equal(await page.textContent('#st-outbox'), 'Outbox 2');
    await h.shot(page, 'phone-offline');

    // The network between phone and laptop stays down while the laptop comes back…
    const isPost = (route) => route.request().method() === 'POST' && new URL(route.request().url()).pathname.endsWith('/measurements');
    let aborted = 0;
    await page.route('**/measurements', async (route) => {
      if (!isPost(route)) return route.continue();
      aborted += 1;
      return route.abort('connectionrefused');
    });
    gateway = system.track(await h.startGateway({ domain: DOMAIN, dataDir, httpPort, httpsPort }));
    t.diagnostic('gateway restarted on the same data directory');

    // …and the page is reloaded: the same agent, the same outbox.
    await page.reload();
    await page.waitForSelector('#field:not([hidden])');
    view = await h.phoneView(page);
    assert.equal(view.agent, agent.agentId, 'a reload rejoins as the same agent');
    assert.deepEqual(view.pending.map((i) => i.readingId), [r2, r3], 'the outbox survived the reload');
    await h.waitFor('a send from the reloaded page', async () => aborted >= 1);
    const agents = (await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/agents`)).body.agents;
    assert.equal(agents.length, 1, 'no second agent was made by the reload');

    // Now the gateway stores each reading but its answer is lost once: the phone retries the
    // same id and is told "duplicate".
    await page.unroute('**/measurements');
    const answered = new Set();
    let lostAnswers = 0;
    await page.route('**/measurements', async (route) => {
      if (!isPost(route)) return route.continue();
      const id = JSON.parse(route.request().postData()).readingId;
      if (answered.has(id)) return route.continue();
      answered.add(id);
      const response = await route.fetch();
      assert.equal(response.status(), 201);
      lostAnswers += 1;
      return route.abort('connectionreset');
    });
    await page.click('#btn-retry');  // "Send now"
    await h.waitFor('the outbox to empty', async () => (await h.phoneView(page)).pending.length === 0, { timeoutMs: 60000 });
    assert.equal(lostAnswers, 2);
    view = await h.phoneView(page);
    for (const id of [r2, r3]) {
      const sent = view.sent.find((s) => s.readingId === id);
      assert.equal(sent.duplicate, true, `${id}: the retry was answered as a duplicate`);
      assert.ok(sent.attempts >= 2);
    }
    await page.unroute('**/measurements');

    const r4 = await typeReading('0.40');
    await h.waitFor('R4 acknowledged', async () => (await h.phoneView(page)).sent.some((s) => s.readingId === r4 && !s.duplicate));

    // A permanent refusal (as the gateway answers a reading it will never take) is shown and
    // not retried, and does not hold back the next reading.
    await page.route('**/measurements', (route) => (isPost(route)
      ? route.fulfill({ status: 422, contentType: 'application/json', body: '{"error":"the position is outside the session\'s field"}' })
      : route.continue()), { times: 1 });
    const r5 = await typeReading('0.45');
    await page.waitForSelector(`#outbox-list li.rejected[data-reading-id="${r5}"]`);
    assert.match(await page.textContent(`#outbox-list li.rejected[data-reading-id="${r5}"]`), /Refused \(422\): the position is outside/);
    assert.equal(await page.textContent('#st-outbox'), 'Outbox 0 · 1 refused');
    await h.shot(page, 'phone-refused');
    const r6 = await typeReading('0.50');
    await h.waitFor('R6 acknowledged', async () => (await h.phoneView(page)).sent.some((s) => s.readingId === r6));
    view = await h.phoneView(page);
    assert.equal(view.rejected.find((i) => i.readingId === r5).attempts, 1, 'a refused reading is not sent again');
    await page.click(`#outbox-list li.rejected[data-reading-id="${r5}"] button`);
    await page.waitForFunction(() => document.getElementById('st-outbox').textContent === 'Outbox 0');

    // --- Exactly once, in the gateway and in the recorder's store --------------------------
    const expected = [r1, r2, r3, r4, r6];
    const values = [0.25, 0.30, 0.35, 0.40, 0.50];
    const stored = await h.allReadings(gateway.base, sessionId);
    assert.deepEqual(stored.map(storedId), expected, 'each reading once, in the order taken');
    assert.deepEqual(stored.map((r) => r.value), values);
    assert.ok(stored.every((r) => r.source === 'manual' && r.agentId === agent.agentId));
    await h.waitFor('the journal to be acknowledged by the recorder', async () =>
      Number((await h.api(gateway.base, 'GET', '/healthz')).body.journalPending) === 0);
    const rows = await h.waitFor('the recorder\'s export to hold every reading', async () => {
      const { stdout } = await run(h.BIONIC, ['export', '--session', sessionId, '--format', 'csv', '--store', store]);
      const lines = stdout.trim().split('\n');
      return lines.length - 1 === expected.length ? lines : null;
    });
    const header = rows[0].split(',');
    const idColumn = header.indexOf('measurement_id');
    assert.ok(idColumn >= 0, rows[0]);
    const exportedIds = rows.slice(1).map((line) => line.split(',')[idColumn]);
    assert.equal(new Set(exportedIds).size, expected.length, 'no reading twice in the store');
    for (const id of expected) {
      assert.equal(exportedIds.filter((e) => e.endsWith(id)).length, 1, `${id} once in the export`);
    }
    assert.deepEqual(phone.errors, []);
  });
});

// A 80 m × 60 m field with a 20 m × 20 m pond: cells 3–4 × 2–3 are obstacles.
const WALK_ORIGIN = { latDeg: 52.2297, lonDeg: 21.0122 };
const WALK_CELL_M = 10;
const walkAt = (eastM, northM) => h.fromLocal(WALK_ORIGIN, { eastM, northM });
const walkRing = (points) => {
  const r = points.map(([e, n]) => { const p = walkAt(e, n); return [p.lonDeg, p.latDeg]; });
  return [[...r, r[0]]];
};
const WALK_FIELD = {
  type: 'FeatureCollection',
  features: [
    { type: 'Feature', properties: { role: 'boundary' }, geometry: { type: 'Polygon', coordinates: walkRing([[0, 0], [80, 0], [80, 60], [0, 60]]) } },
    { type: 'Feature', properties: { role: 'nogo', name: 'pond' }, geometry: { type: 'Polygon', coordinates: walkRing([[30, 20], [50, 20], [50, 40], [30, 40]]) } },
  ],
};
const OUTAGE_MS = 90000;
const OFFLINE_READINGS = 9;
const cellKey = (c) => `${c.col ?? 0},${c.row ?? 0}`;

test('offline for 90 s, the arrow leads only to new cells, every reading is stored once after; a new link in the same tab joins', { timeout: 150000 }, async (t) => {
  await withSystem('offline-walk', { domain: DOMAIN }, async (system) => {
    const { dataDir, base, browser } = system;
    let { gateway } = system;
    const { httpPort, httpsPort } = gateway;
    const created = await h.api(base, 'POST', '/api/v1/sessions', {
      name: 'e2e offline walk', variable: 'vwc', unit: 'm3/m3', valueMin: 0, valueMax: 0.7,
      cellSizeM: WALK_CELL_M, fieldGeojson: JSON.stringify(WALK_FIELD), maxGpsAccuracyM: 25,
    });
    assert.equal(created.status, 201, JSON.stringify(created.body));
    const sessionId = created.body.session.sessionId;
    const session = (await h.api(base, 'GET', `/api/v1/sessions/${sessionId}`)).body;
    assert.deepEqual([session.grid.widthCells, session.grid.heightCells], [8, 6]);
    const obstacles = new Set(session.obstacles.map(cellKey));
    for (const c of ['3,2', '4,2', '3,3', '4,3']) assert.ok(obstacles.has(c), `pond cell ${c} is an obstacle`);
    const centreOf = (c) => h.fromLocal({ latDeg: session.grid.originLatDeg, lonDeg: session.grid.originLonDeg },
      { eastM: (c.col + 0.5) * WALK_CELL_M, northM: (c.row + 0.5) * WALK_CELL_M });

    const phone = await h.newPhone(browser, { position: centreOf({ col: 1, row: 1 }) });
    const { page } = phone;
    // The page's timers and Date from here on are Playwright's: they run at the normal pace
    // until the test moves them on.
    await page.clock.install();
    await phone.setHeading(90);
    const agent = await h.joinPhone(phone, base, new URL(created.body.joinUrl).hash, 'Walker');

    // One reading online; the planner answers with a goal and its route.
    const first = await h.typeReading(page, '0.20');
    const goal = await h.waitFor('the goal for the first reading', async () => {
      const r = await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/agents/${agent.agentId}/goal`, undefined, agent.agentToken);
      return r.status === 200 && r.body.forReadingId === first ? r.body : null;
    });
    await h.waitFor('the phone to show the goal', async () => (await h.phoneView(page)).prompt === 'walk');
    t.diagnostic(`goal ${goal.seq}: waypoint ${cellKey(goal.waypoint)}, route ${(goal.route ?? []).map(cellKey).join(' ')}`);

    // --- The laptop goes away for 90 s -------------------------------------------------------
    await gateway.stop();
    await page.waitForFunction(() => document.getElementById('st-link').textContent === 'Offline');
    const measured = new Set([cellKey({ col: 1, row: 1 })]);
    const walked = [];
    const arrowCell = () => page.evaluate(() => {
      const a = document.getElementById('arrow');
      const state = document.getElementById('prompt').dataset.state;
      if (a.hasAttribute('hidden') || !['walk', 'saved-offline'].includes(state)) return null;
      return { col: Number(a.dataset.col), row: Number(a.dataset.row) };
    });
    for (let i = 1; i <= OFFLINE_READINGS; i++) {
      const cell = await h.waitFor(`the arrow before offline reading ${i}`, arrowCell);
      assert.ok(!measured.has(cellKey(cell)), `reading ${i}: the arrow leads back to ${cellKey(cell)}, measured already (${[...measured].join(' ')})`);
      assert.ok(!obstacles.has(cellKey(cell)), `reading ${i}: the arrow leads into obstacle ${cellKey(cell)}`);
      if (i === 1) assert.equal(cellKey(cell), cellKey(goal.waypoint), 'first the planner\'s waypoint');
      await phone.moveTo(centreOf(cell));
      await page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'go');
      const id = await h.typeReading(page, (0.21 + i / 100).toFixed(2));
      walked.push({ id, cell });
      measured.add(cellKey(cell));
      await page.clock.fastForward(OUTAGE_MS / OFFLINE_READINGS);
      // The headline counts what waits for the laptop.
      const counted = i === 1 ? '1 reading waits for the laptop' : `${i} readings wait for the laptop`;
      await h.waitFor(`the headline to say "${counted}"`, async () => (await h.phoneView(page)).promptText.startsWith(counted));
      assert.equal((await h.phoneView(page)).link, 'Offline');
    }
    t.diagnostic(`walked offline: ${walked.map((w) => cellKey(w.cell)).join(' → ')}`);
    const route = [goal.waypoint, ...(goal.route ?? [])].map(cellKey).filter((c, i, all) => all.indexOf(c) === i && c !== '1,1');
    assert.deepEqual(walked.slice(0, Math.min(route.length, 3)).map((w) => cellKey(w.cell)), route.slice(0, 3), 'the rest of the route first');
    let view = await h.phoneView(page);
    assert.deepEqual(view.pending.map((i) => i.readingId), walked.map((w) => w.id));
    await h.shot(page, 'phone-offline-walk');

    // --- The laptop is back --------------------------------------------------------------------
    gateway = system.track(await h.startGateway({ domain: DOMAIN, dataDir, httpPort, httpsPort }));
    await page.waitForFunction(() => document.getElementById('st-link').textContent === 'Live', null, { timeout: 60000 });
    await h.waitFor('the outbox to empty by itself', async () => (await h.phoneView(page)).pending.length === 0, { timeoutMs: 60000 });
    view = await h.phoneView(page);
    assert.deepEqual(view.rejected, [], 'nothing refused');

    const stored = await h.allReadings(gateway.base, sessionId);
    assert.deepEqual(stored.map((r) => r.readingId), [first, ...walked.map((w) => w.id)], 'each reading once, in the order taken');
    const offlineCells = stored.slice(1).map((r) => cellKey(r.cell ?? {}));
    assert.equal(new Set(offlineCells).size, OFFLINE_READINGS, `no two offline readings in one cell: ${offlineCells.join(' ')}`);
    assert.deepEqual(offlineCells, walked.map((w) => cellKey(w.cell)), 'each where the arrow led');
    assert.ok(!offlineCells.includes('1,1'), 'not back where the walk began');

    // --- The next session's link, opened in the same tab --------------------------------------
    // The session ends; the tab shows it ended. Opening the next session's join link there
    // changes only the fragment, and the page joins the new session without a manual reload.
    assert.equal((await h.api(base, 'POST', `/api/v1/sessions/${sessionId}/end`, {})).status, 200);
    await page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'ended');
    const next = await h.api(base, 'POST', '/api/v1/sessions', {
      name: 'e2e offline walk, next', variable: 'vwc', unit: 'm3/m3', valueMin: 0, valueMax: 0.7,
      cellSizeM: WALK_CELL_M, fieldGeojson: JSON.stringify(WALK_FIELD), maxGpsAccuracyM: 25,
    });
    assert.equal(next.status, 201, JSON.stringify(next.body));
    await page.evaluate((hash) => { location.hash = hash; }, new URL(next.body.joinUrl).hash);
    await page.waitForFunction(() => !document.getElementById('join').hidden
      && document.getElementById('join-session').textContent === 'e2e offline walk, next');
    // A link whose token the laptop does not know (an old QR code, a laptop started afresh)
    // says what happened and what to do.
    await page.evaluate((sid) => { location.hash = `s=${sid}&t=not-a-token`; }, next.body.session.sessionId);
    await page.waitForFunction(() => /does not know this join link/.test(document.getElementById('join-error').textContent));
    assert.match(await page.textContent('#join-error'), /restarted with new data, or the link is old\. Open the newest join link from the laptop, or scan its QR code again/);
    assert.deepEqual(phone.errors, []);
  });
});
