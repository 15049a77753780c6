// The phone's link chip follows evidence, and the "there" state asks for one reading per goal.
// The phone reaches the gateway through a relay that can swallow every packet without a reset
// (walking out of Wi-Fi range): the chip must turn Offline within the heartbeat window and back
// to Live when packets flow again, a reading taken meanwhile says how many readings wait and to
// walk on to a new cell, and is delivered after, and the dashboard shows that phone offline and
// live again. Readings are typed by hand. Domain 182.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';
import { openDashboard, withSystem } from './scenario.mjs';

const DOMAIN = 182;
const ORIGIN = { latDeg: 52.2297, lonDeg: 21.0122 };
const CELL_M = 10;
// The gateway's heartbeat is 5 s, the page calls the link lost after 2.5 of them; its check
// runs once a second, and the swallow starts at some phase of the heartbeat.
const OFFLINE_WITHIN_MS = 2.5 * 5000 + 1000 + 1500;

const centreOf = (cell) => h.fromLocal(ORIGIN, { eastM: (cell.col + 0.5) * CELL_M, northM: (cell.row + 0.5) * CELL_M });

test('a swallowed-packet drop turns the chip Offline and back; one reading per goal', { timeout: 200000 }, async (t) => {
  await withSystem('link', { domain: DOMAIN }, async ({ gateway, browser, atEnd }) => {
    const created = await h.api(gateway.base, 'POST', '/api/v1/sessions', {
      name: 'e2e link', variable: 'vwc', unit: 'm3/m3', valueMin: 0, valueMax: 0.7,
      grid: { originLatDeg: ORIGIN.latDeg, originLonDeg: ORIGIN.lonDeg, cellSizeM: CELL_M, widthCells: 8, heightCells: 8 },
    });
    assert.equal(created.status, 201, JSON.stringify(created.body));
    const sessionId = created.body.session.sessionId;
    const joinHash = new URL(created.body.joinUrl).hash;
    const proxy = new h.SwallowingProxy(gateway.httpPort);
    atEnd(() => proxy.close());
    const proxyBase = `http://127.0.0.1:${await proxy.listen()}`;

    const phone = await h.newPhone(browser, { position: centreOf({ col: 1, row: 1 }) });
    await phone.setHeading(0);
    const agent = await h.joinPhone(phone, proxyBase, joinHash, 'Dora');
    const { page } = phone;
    const { page: dashboard } = await openDashboard(browser, gateway.base, { viewport: { width: 1366, height: 768 } }, { session: sessionId });
    const rowLink = () => dashboard.$eval(`#agents tbody tr[data-agent-id="${agent.agentId}"]`, (tr) => tr.dataset.link).catch(() => null);

    await page.waitForFunction(() => document.getElementById('st-link').textContent === 'Live');
    const apiGoal = async () => {
      const r = await h.api(gateway.base, 'GET', `/api/v1/sessions/${sessionId}/agents/${agent.agentId}/goal`, undefined, agent.agentToken);
      return r.status === 200 ? r.body : null;
    };
    // A first reading where Dora stands; the planner answers with a goal.
    const first = await h.typeReading(page, '0.21');
    const goal1 = await h.waitFor('a goal for the first reading', async () => {
      const g = await apiGoal();
      return g?.forReadingId === first ? g : null;
    });
    await page.waitForFunction(() => document.getElementById('prompt').dataset.state !== 'saved');

    // --- The there-state ---------------------------------------------------------------------
    await phone.moveTo(centreOf(goal1.waypoint));
    await page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'go');
    let view = await h.phoneView(page);
    assert.equal(view.promptText, 'You are there: take the reading');
    assert.equal(await page.isHidden('#arrow'), true, 'no arrow inside the target cell');
    assert.equal(view.distance, null, 'no distance either');
    await h.shot(page, 'phone-there');

    // --- Packets swallowed --------------------------------------------------------------------
    proxy.swallow(true);
    const dropAt = Date.now();
    t.diagnostic('the network swallows every packet');
    await h.waitFor('the chip to say Offline', async () => (await h.phoneView(page)).link === 'Offline', { timeoutMs: OFFLINE_WITHIN_MS });
    const offlineAfterMs = Date.now() - dropAt;
    t.diagnostic(`Offline after ${offlineAfterMs} ms`);

    // A reading in the target cell while offline: saved, and the page points on along the route.
    const offlineReading = await h.typeReading(page, '0.25');
    await page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'saved-offline');
    view = await h.phoneView(page);
    assert.equal(view.promptText, '1 reading waits for the laptop — walk on to a new cell');
    assert.match(view.notice, /saved — waiting for the laptop/);
    assert.equal(await page.isVisible('#offline-note'), true);
    assert.equal(view.pending.length, 1);
    const next = goal1.route.find((c) => c.col !== goal1.waypoint.col || c.row !== goal1.waypoint.row);
    if (next) {
      assert.match(view.target, new RegExp(`^to cell ${next.col}, ${next.row}`), 'the arrow leads on along the route');
      assert.equal(await page.isHidden('#arrow'), false);
    }
    await h.shot(page, 'phone-saved-offline');
    // The dashboard, which still reaches the laptop, sees the phone fall silent.
    await h.waitFor('the dashboard to show the phone offline', async () => (await rowLink()) === 'offline', { timeoutMs: 40000 });

    // --- Packets flow again -------------------------------------------------------------------
    proxy.swallow(false);
    const backAt = Date.now();
    await h.waitFor('the chip to say Live again', async () => (await h.phoneView(page)).link === 'Live', { timeoutMs: 20000 });
    t.diagnostic(`Live again after ${Date.now() - backAt} ms`);
    await h.waitFor('the outbox to empty', async () => (await h.phoneView(page)).pending.length === 0, { timeoutMs: 40000 });
    const goal2 = await h.waitFor('a goal for the offline reading', async () => {
      const g = await apiGoal();
      return g?.forReadingId === offlineReading ? g : null;
    });
    assert.ok(Number(goal2.seq) > Number(goal1.seq));
    await h.waitFor('the dashboard to show the phone live', async () => (await rowLink()) === 'live', { timeoutMs: 20000 });

    // --- Online: one prompt per goal -----------------------------------------------------------
    await phone.moveTo(centreOf(goal2.waypoint));
    await page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'go');
    await page.evaluate(() => {
      window.__prompts = [];
      const prompt = document.getElementById('prompt');
      new MutationObserver(() => window.__prompts.push(prompt.dataset.state)).observe(prompt, { attributes: true, childList: true });
    });
    const third = await h.typeReading(page, '0.30');
    const goal3 = await h.waitFor('a goal for the third reading', async () => {
      const g = await apiGoal();
      return g?.forReadingId === third ? g : null;
    });
    await page.waitForFunction(() => {
      const p = window.__prompts;
      const saved = p.indexOf('saved');
      return saved >= 0 && p.slice(saved).some((s) => s !== 'saved');
    });
    // Every render is a mutation: keep the changes, from the first one after the reading.
    const recorded = await page.evaluate(() => window.__prompts);
    const states = recorded.filter((x, i) => i === 0 || x !== recorded[i - 1]);
    while (states[0] === 'go') states.shift();  // re-renders while the dialog was open
    assert.equal(states[0], 'saved', `the first state after the reading: ${recorded}`);
    // "Saved" until the planner answered; what follows is for goal 3 (walk, or go if the planner
    // sends Dora to the same cell again).
    assert.ok(states.length >= 2 && states[1] !== 'saved', `${recorded}`);
    assert.ok(Number(goal3.seq) > Number(goal2.seq));

    const stored = await h.allReadings(gateway.base, sessionId);
    assert.deepEqual(stored.map((r) => r.readingId), [first, offlineReading, third], 'each reading once');
    assert.deepEqual(phone.errors, []);
  });
});
