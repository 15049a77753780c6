// A sensor of another profile than the TEROS-12: the dashboard creates a session from its pH
// preset, a phone connects the firmware simulator's soil-ph probe, takes readings where the
// planner sends it, each stored with the probe's pH as its value and the probe's temperature in
// the Sensor message, and the kriged map is of pH. The same probe on a phone of a vwc session:
// the phone says the sensor does not report vwc, and Get Reading opens the box to type the
// value instead of reading it. Domain 187.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';
import { openDashboard, sessionCreated, withSystem } from './scenario.mjs';

const DOMAIN = 187;
// The field: 6 × 6 cells of 10 m, south-west corner in Branch Brook Park (Newark, NJ).
const ORIGIN = { latDeg: 40.7636, lonDeg: -74.1721 };
const CELL_M = 10;
const SIZE = 6;
const READINGS = 4;  // kriging starts at 3
const SENSOR_ID = 'BIONIC-PH01-PH-00000001';
const PH_ARGS = ['--profile', 'soil-ph', '--seed', '21'];
const at = (eastM, northM) => h.fromLocal(ORIGIN, { eastM, northM });

test('a soil pH probe: a pH session, readings of its pH channel, a map of pH; refused for vwc', { timeout: 120000 }, async (t) => {
  await withSystem('sensor-profile', { domain: DOMAIN }, async ({ base, browser, atEnd }) => {
    // --- The dashboard creates a session of the pH preset --------------------------------------
    const { page: dashboard, errors: dashboardErrors } = await openDashboard(browser, base, { viewport: { width: 1280, height: 1200 } });
    await dashboard.waitForSelector('#create:not([hidden])');
    await dashboard.fill('input[name=name]', 'e2e soil pH');
    await dashboard.selectOption('select[name=variable]', 'ph');
    const preset = await dashboard.evaluate(() => ['unit', 'valueMin', 'valueMax'].map((n) => document.querySelector(`input[name=${n}]`).value));
    assert.deepEqual(preset, ['pH', '0', '14'], 'the preset fills the unit and the range');
    await dashboard.fill('input[name=widthCells]', String(SIZE));
    await dashboard.fill('input[name=heightCells]', String(SIZE));
    await dashboard.fill('input[name=cellSizeM]', String(CELL_M));
    await dashboard.check('input[name=placement][value=fixed]');
    await dashboard.fill('input[name=originLatDeg]', String(ORIGIN.latDeg));
    await dashboard.fill('input[name=originLonDeg]', String(ORIGIN.lonDeg));
    await dashboard.click('#btn-create');
    const { joinHash, sessionId, session } = await sessionCreated(dashboard, base);
    assert.deepEqual([session.variable, session.unit, session.valueMin, session.valueMax], ['ph', 'pH', 0, 14]);
    assert.deepEqual(session.grid, { originLatDeg: ORIGIN.latDeg, originLonDeg: ORIGIN.lonDeg, cellSizeM: CELL_M, widthCells: SIZE, heightCells: SIZE });

    // --- A phone with the pH probe -------------------------------------------------------------
    const phone = await h.newPhone(browser, { position: at(15, 15) });
    const sim = new h.SimSensor('sim-ph', PH_ARGS);
    atEnd(() => sim.stop());
    await sim.attach(phone.page);
    await phone.setHeading(0);
    const agent = await h.joinPhone(phone, base, joinHash, 'Ana');
    const { page } = phone;
    await page.click('#btn-sensor');
    await page.waitForFunction((id) => document.getElementById('me-sensor').textContent === id, SENSOR_ID);
    assert.deepEqual(sim.requests, ['PING r1', 'INFO r2']);
    const info = sim.responses.find((r) => r.type === 'info');
    assert.equal(info.profile, 'soil-ph');
    assert.deepEqual(info.channels.map((c) => [c.name, c.unit]), [['ph', 'pH'], ['temperature', 'degC']]);
    await page.waitForFunction(() => document.getElementById('notice').textContent === 'Sensor connected: Get Reading now reads it.');

    const stored = () => h.allReadings(base, sessionId);
    const apiGoal = async () => {
      const r = await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/agents/${agent.agentId}/goal`, undefined, agent.agentToken);
      return r.status === 200 ? r.body : null;
    };
    async function takeReading() {
      const before = (await stored()).length;
      const readsBefore = sim.readings().length;
      await page.click('#btn-read');
      await h.waitFor('the reading to be stored', async () => (await stored()).length === before + 1);
      await h.waitFor('the outbox to empty', async () => (await h.phoneView(page)).pending.length === 0);
      assert.equal(sim.readings().length, readsBefore + 1, 'one READ per Get Reading');
      return (await h.phoneView(page)).sent[0].readingId;
    }

    // Each reading where the planner sent the phone: moved to its waypoint, the prompt green.
    const readingIds = [];
    for (let i = 0; i < READINGS; i++) {
      readingIds.push(await takeReading());
      if (i === READINGS - 1) break;
      const goal = await h.waitFor(`the goal for reading ${i + 1}`, async () => {
        const g = await apiGoal();
        return g?.forReadingId === readingIds[i] ? g : null;
      });
      await phone.moveTo(at((goal.waypoint.col + 0.5) * CELL_M, (goal.waypoint.row + 0.5) * CELL_M));
      await page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'go');
    }

    // --- What was stored: the probe's pH and temperature, from its responses -------------------
    const all = await stored();
    const sent = sim.readings();
    assert.equal(all.length, READINGS);
    assert.deepEqual(all.map((r) => r.readingId), readingIds);
    assert.equal(new Set(all.map((r) => `${r.cell.col},${r.cell.row}`)).size, READINGS, 'each reading in another cell');
    for (const [i, r] of all.entries()) {
      assert.equal(sent[i].status.ph, 'ok', JSON.stringify(sent[i]));
      assert.equal(r.source, 'ble');
      assert.equal(r.value, sent[i].channels.ph, `reading ${i + 1}'s value is the probe's pH`);
      assert.equal(r.sensor.sensorId, SENSOR_ID);
      assert.equal(r.sensor.temperatureC, sent[i].channels.temperature, 'the probe\'s temperature is recorded');
      assert.equal(r.sensor.vwcM3m3, undefined);
      assert.equal(r.sensor.ecUsCm, undefined);
    }
    t.diagnostic(`pH readings ${all.map((r) => r.value).join(', ')} in cells ${all.map((r) => `${r.cell.col},${r.cell.row}`).join(' ')}`);

    // --- The kriged map of pH covers the grid within the readings' range -----------------------
    const map = await h.waitFor('the kriged map of every reading', async () => {
      const m = await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/map`);
      return m.status === 200 && Number(m.body.measurementCount) === READINGS && !m.body.provisional ? m.body : null;
    }, { timeoutMs: 30000 });
    assert.deepEqual([map.widthCells, map.heightCells], [SIZE, SIZE]);
    assert.equal(map.estimate.length, SIZE * SIZE);
    const values = all.map((r) => r.value);
    const lo = Math.min(...values);
    const hi = Math.max(...values);
    // Kriging weights may be negative: an estimate may overshoot the readings a little.
    const tolerance = 0.1 * (hi - lo) + 0.05;
    for (const [i, v] of map.estimate.map(Number).entries()) {
      assert.ok(Number.isFinite(v) && v >= lo - tolerance && v <= hi + tolerance, `cell ${i}: estimate ${v} outside ${lo}–${hi}`);
    }
    await dashboard.waitForFunction((v) => Number(document.getElementById('map').dataset.mapVersion) >= v
      && document.getElementById('map-caption').textContent.startsWith('Estimated ph in pH'), Number(map.version));
    assert.deepEqual(dashboardErrors, []);
    assert.deepEqual(phone.errors, []);

    // --- The same probe in a vwc session: no READ, the value is typed --------------------------
    const created = await h.api(base, 'POST', '/api/v1/sessions', {
      name: 'e2e vwc with a pH probe', variable: 'vwc', unit: 'm3/m3', valueMin: 0, valueMax: 0.7, maxGpsAccuracyM: 25,
      grid: { originLatDeg: ORIGIN.latDeg, originLonDeg: ORIGIN.lonDeg, cellSizeM: CELL_M, widthCells: SIZE, heightCells: SIZE },
    });
    assert.equal(created.status, 201, JSON.stringify(created.body));
    const vwcSession = created.body.session.sessionId;
    const other = await h.newPhone(browser, { position: at(25, 25) });
    const otherSim = new h.SimSensor('sim-ph-vwc', PH_ARGS);
    atEnd(() => otherSim.stop());
    await otherSim.attach(other.page);
    await h.joinPhone(other, base, new URL(created.body.joinUrl).hash, 'Ben');
    await other.page.click('#btn-sensor');
    const refusal = 'The sensor reports ph, temperature; this session records vwc: type the values.';
    await other.page.waitForFunction((text) => document.getElementById('notice').textContent === text, refusal);
    await other.page.waitForFunction(() => !document.getElementById('btn-read').disabled);
    await other.page.click('#btn-read');
    await other.page.waitForSelector('#manual[open]');
    assert.equal(await other.page.textContent('#manual-why'), refusal);
    assert.equal(await other.page.isVisible('#manual-why'), true);
    await other.page.fill('#manual-value', '0.27');
    await other.page.click('#manual-save');
    const typed = await h.waitFor('the typed reading to be stored', async () => {
      const list = await h.allReadings(base, vwcSession);
      return list.length === 1 ? list[0] : null;
    });
    assert.equal(typed.source, 'manual');
    assert.equal(typed.value, 0.27);
    assert.deepEqual(otherSim.requests, ['PING r1', 'INFO r2'], 'no READ of a channel the probe has not');
    assert.deepEqual(other.errors, []);
  });
});
