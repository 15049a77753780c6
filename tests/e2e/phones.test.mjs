// Two phones in one session, against the real system: the dashboard creates the session, each
// phone joins from the QR link, gets GPS and compass from the emulation, reads a Bluetooth
// sensor that is the firmware simulator, walks where its arrow points until the green prompt
// appears, takes a reading, and receives its next goal; the dashboard shows both people and
// the map. Domain 180.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import tls from 'node:tls';
import * as h from './harness.mjs';
import { openDashboard, sessionCreated, withSystem } from './scenario.mjs';

/** SHA-256 fingerprint of the certificate a TLS server presents, as "AB:CD:…". */
function servedFingerprint(port) {
  return new Promise((resolve, reject) => {
    // Self-signed: nothing to verify against; the fingerprint is what the test compares.
    const socket = tls.connect({ host: '127.0.0.1', port, rejectUnauthorized: false }, () => {
      resolve(socket.getPeerCertificate().fingerprint256);
      socket.end();
    });
    socket.on('error', reject);
  });
}

const DOMAIN = 180;
// The field: 8 × 8 cells of 10 m, south-west corner in Branch Brook Park (Newark, NJ).
const ORIGIN = { latDeg: 40.7636, lonDeg: -74.1721 };
const CELL_M = 10;
const ROUNDS = 2;          // goals walked to per phone, after the first reading
const STEP_M = 3;          // a person's stride between GPS updates, roughly
const MAX_STEPS = 40;

test('two phones walk to their goals, read the simulated sensor, and the dashboard follows', { timeout: 150000 }, async (t) => {
  await withSystem('phones', { domain: DOMAIN }, async ({ gateway, base, browser, atEnd }) => {
    // --- The dashboard creates the session --------------------------------------------------
    const { page: dashboard, errors: dashboardErrors } = await openDashboard(browser, base, { viewport: { width: 1280, height: 1600 } });
    await dashboard.waitForSelector('#create:not([hidden])');  // no session yet: the form is open
    const fp = await dashboard.waitForFunction(() => document.getElementById('fingerprint').dataset.present === 'yes');
    assert.ok(fp);
    const health = (await h.api(base, 'GET', '/healthz')).body;
    // It may wrap only after a colon: 31 break opportunities, and no byte pair on two lines.
    const wrapping = await dashboard.evaluate(() => {
      const el = document.getElementById('fingerprint');
      const pairs = [...el.childNodes].filter((n) => n.nodeType === Node.TEXT_NODE);
      const split = pairs.filter((n) => {
        const range = document.createRange();
        range.selectNodeContents(n);
        return range.getClientRects().length > 1;
      });
      return { breaks: el.querySelectorAll('wbr').length, pairs: pairs.length, split: split.length };
    });
    assert.deepEqual(wrapping, { breaks: 31, pairs: 32, split: 0 });
    assert.equal(await dashboard.textContent('#fingerprint'), await servedFingerprint(gateway.httpsPort),
      'the dashboard shows the fingerprint of the certificate phones are served');
    assert.equal(await dashboard.textContent('#fingerprint'),
      health.certificateSha256.replace(/[^0-9a-f]/gi, '').toUpperCase().match(/../g).join(':'));
    await dashboard.fill('input[name=name]', 'e2e two phones');
    await dashboard.fill('input[name=widthCells]', '8');
    await dashboard.fill('input[name=heightCells]', '8');
    await dashboard.fill('input[name=cellSizeM]', String(CELL_M));
    await dashboard.check('input[name=placement][value=fixed]');
    await dashboard.fill('input[name=originLatDeg]', String(ORIGIN.latDeg));
    await dashboard.fill('input[name=originLonDeg]', String(ORIGIN.lonDeg));
    await dashboard.fill('input[name=cellSizeM]', '0.1');
    await dashboard.click('#btn-create');
    assert.match(await dashboard.textContent('#create-error'), /cell size must be from 0\.5 to 1000 m/, 'the form refuses a bad cell size');
    await dashboard.fill('input[name=cellSizeM]', String(CELL_M));
    await dashboard.click('#btn-create');
    const { joinHash, sessionId, session } = await sessionCreated(dashboard, base);
    assert.equal(session.name, 'e2e two phones');
    assert.deepEqual(session.grid, { originLatDeg: ORIGIN.latDeg, originLonDeg: ORIGIN.lonDeg, cellSizeM: CELL_M, widthCells: 8, heightCells: 8 });
    await dashboard.waitForFunction(() => document.getElementById('qr').naturalWidth > 0);
    t.diagnostic(`session ${sessionId} created from the dashboard`);

    // Over plain HTTP from a LAN name the page is no secure context: it says so and stops.
    const insecure = await (await browser.newContext()).newPage();
    await insecure.goto(`http://${h.INSECURE_HOST}:${gateway.httpPort}/app/${joinHash}`);
    await insecure.waitForSelector('#insecure:not([hidden])');
    assert.match(await insecure.textContent('#insecure'), /not a\s+secure context/);
    assert.equal(await insecure.isHidden('#join'), true);
    await h.shot(insecure, 'phone-insecure');
    await insecure.context().close();

    // Over HTTPS (what phones on the field network use) the same page loads.
    const secure = await (await browser.newContext({ ignoreHTTPSErrors: true })).newPage();
    await secure.goto(`https://127.0.0.1:${gateway.httpsPort}/app/${joinHash}`);
    await secure.waitForSelector('#join:not([hidden])');
    assert.equal(await secure.evaluate(() => window.isSecureContext), true);
    await h.shot(secure, 'phone-join');
    await secure.context().close();

    // --- Two phones join, with a simulated sensor each --------------------------------------
    const people = [
      { name: 'Ana', start: { eastM: 15, northM: 15 }, heading: 0, seed: '11', serial: 'T12-0000000A' },
      { name: 'Ben', start: { eastM: 64, northM: 66 }, heading: 200, seed: '12', serial: 'T12-0000000B' },
    ];
    for (const p of people) {
      p.phone = await h.newPhone(browser, { position: h.fromLocal(ORIGIN, p.start), accuracyM: p.name === 'Ben' ? 40 : 4 });
      p.sim = new h.SimSensor(`sim-${p.name}`, ['--seed', p.seed, '--serial', p.serial]);
      atEnd(() => p.sim.stop());
      await p.sim.attach(p.phone.page);
      await p.phone.setHeading(p.heading);
      p.agent = await h.joinPhone(p.phone, base, joinHash, p.name);
      assert.match(p.agent.agentId, /\S/);
      await p.phone.page.waitForFunction(() => document.getElementById('me-wakelock').textContent === 'kept on');
    }
    t.diagnostic('both phones joined');

    // Ben's GPS is poor: Get Reading stays off and says why, until the fix improves.
    const ben = people[1];
    // Until the first goal arrives the headline itself says why (the gate line stays empty).
    await ben.phone.page.waitForFunction(() => {
      const gate = document.getElementById('gate');
      return gate.dataset.code === 'accuracy' && gate.textContent !== '';
    });
    await h.shot(ben.phone.page, 'phone-accuracy-gate');
    let view = await h.phoneView(ben.phone.page);
    assert.equal(view.readDisabled, true);
    assert.match(view.gateText, /±40 m; this session needs ±25 m/);
    await ben.phone.moveTo(ben.phone.position, 5);
    await ben.phone.page.waitForFunction(() => !document.getElementById('btn-read').disabled);

    // Pair the sensors: the page finds the Nordic UART Service, subscribes, PINGs and INFOs.
    for (const p of people) {
      await p.phone.page.click('#btn-sensor');
      await p.phone.page.waitForFunction((id) => document.getElementById('me-sensor').textContent === id, `METER-TER12-${p.serial}`);
      const options = await p.phone.page.evaluate(() => window.__bionicRequestDeviceOptions);
      assert.deepEqual(options, { filters: [{ services: ['6e400001-b5a3-f393-e0a9-e50e24dcca9e'] }] });
      assert.deepEqual(p.sim.requests, ['PING r1', 'INFO r2']);
    }

    // --- Readings, goals, walking -----------------------------------------------------------
    const stored = () => h.allReadings(base, sessionId);
    const readingsOf = async (agentId) => (await stored()).filter((r) => r.agentId === agentId);
    const apiGoal = async (p) => {
      const r = await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/agents/${p.agent.agentId}/goal`, undefined, p.agent.agentToken);
      return r.status === 200 ? r.body : null;
    };

    async function takeReading(p) {
      const before = (await readingsOf(p.agent.agentId)).length;
      const readsBefore = p.sim.readings().length;
      await p.phone.page.click('#btn-read');
      await h.waitFor(`${p.name}'s reading to be stored`, async () => (await readingsOf(p.agent.agentId)).length === before + 1);
      await h.waitFor(`${p.name}'s outbox to empty`, async () => (await h.phoneView(p.phone.page)).pending.length === 0);
      assert.equal(p.sim.readings().length, readsBefore + 1, 'one READ per Get Reading');
      await p.phone.page.waitForFunction(() => /reached the laptop ✓/.test(document.getElementById('notice').textContent));
      const view = await h.phoneView(p.phone.page);
      return view.sent[0].readingId;
    }

    async function waitForGoalAfter(p, readingId) {
      const goal = await h.waitFor(`a goal for ${p.name}'s reading ${readingId}`, async () => {
        const g = await apiGoal(p);
        return g && g.forReadingId === readingId ? g : null;
      });
      // The phone shows it: its arrow leads to the goal's waypoint.
      await p.phone.page.waitForFunction((w) => document.getElementById('target').textContent.startsWith(`to cell ${w.col}, ${w.row}`), goal.waypoint);
      return goal;
    }

    /** Walks like a person: looks at the arrow, steps that way, until the prompt turns green. */
    async function walk(p, goal) {
      const target = { latDeg: goal.waypointLatDeg, lonDeg: goal.waypointLonDeg };
      for (let stepNo = 0; stepNo < MAX_STEPS; stepNo++) {
        const v = await h.phoneView(p.phone.page);
        if (v.prompt === 'go') return stepNo;
        assert.equal(v.prompt, 'walk', `${p.name}: ${v.promptText}`);
        // The arrow must point at the waypoint relative to the compass, within a degree.
        const { bearingDeg, distanceM } = distance(p.phone.position, target);
        const expected = ((bearingDeg - p.heading) % 360 + 360) % 360;
        const diff = Math.abs(((v.angle - expected + 540) % 360) - 180);
        assert.ok(diff < 1, `${p.name}: arrow ${v.angle}° with heading ${p.heading}°, expected ${expected.toFixed(1)}°`);
        assert.ok(Math.abs(v.distance - distanceM) < 0.2, `${p.name}: distance ${v.distance} m, expected ${distanceM.toFixed(1)} m`);
        // Walk where the arrow points: heading + arrow angle is the bearing on the ground.
        const next = h.step(p.phone.position, p.heading + v.angle, Math.min(STEP_M, v.distance));
        await p.phone.moveTo(next);
        // People turn as they walk: a new compass heading each step.
        p.heading = (p.heading + 67) % 360;
        await p.phone.setHeading(p.heading);
        // The page has both once it shows the new heading and the distance from the new place,
        // or, inside the target cell, no arrow but "You are there".
        await p.phone.page.waitForFunction(([heading, metres]) =>
          document.getElementById('st-compass').textContent === `Compass ${heading}°`
          && (Math.abs(Number(document.getElementById('arrow').dataset.distance) - metres) < 0.2
            || document.getElementById('prompt').dataset.state === 'go'),
        [p.heading, distance(next, target).distanceM]);
      }
      throw new Error(`${p.name} did not reach the waypoint in ${MAX_STEPS} steps`);
    }

    function distance(from, to) {
      const d = h.toLocal(from, to);
      return { distanceM: Math.hypot(d.eastM, d.northM), bearingDeg: ((Math.atan2(d.eastM, d.northM) * 180) / Math.PI + 360) % 360 };
    }

    // First readings where they stand (a phone may already have a goal from its position
    // alone; the planner answers each reading with a new one).
    for (const p of people) {
      p.readingIds = [await takeReading(p)];
      p.goals = [await waitForGoalAfter(p, p.readingIds[0])];
    }
    t.diagnostic('first readings stored, first goals shown');

    for (let round = 0; round < ROUNDS; round++) {
      for (const p of people) {
        const goal = p.goals.at(-1);
        assert.equal(goal.finished, false);
        const steps = await walk(p, goal);
        const v = await h.phoneView(p.phone.page);
        if (round === 0) await h.shot(p.phone.page, `phone-${p.name}-green`);
        assert.match(v.promptText, /You are there: take the reading/);
        assert.equal(v.promptColour, 'rgb(20, 83, 45)', 'the prompt is green');
        assert.equal(v.angle, null, 'no arrow inside the target cell');
        const id = await takeReading(p);
        p.readingIds.push(id);
        const next = await waitForGoalAfter(p, id);
        assert.ok(Number(next.seq) > Number(goal.seq), 'a newer goal');
        p.goals.push(next);
        t.diagnostic(`${p.name}: round ${round + 1} in ${steps} steps, reading ${id}, next waypoint ${next.waypoint.col},${next.waypoint.row}`);
      }
    }

    // --- What was stored --------------------------------------------------------------------
    const all = await stored();
    assert.equal(all.length, people.length * (ROUNDS + 1));
    for (const p of people) {
      const mine = all.filter((r) => r.agentId === p.agent.agentId);
      const sent = p.sim.readings();
      assert.deepEqual(mine.map((r) => r.readingId), p.readingIds, `${p.name}'s reading ids, as the phone chose them`);
      assert.deepEqual(mine.map((r) => r.value), sent.map((r) => r.vwc_m3m3), `${p.name}'s values are the sensor's`);
      for (const [i, r] of mine.entries()) {
        assert.equal(r.source, 'ble');
        assert.equal(r.sensor.sensorId, `METER-TER12-${p.serial}`);
        assert.equal(r.sensor.temperatureC, sent[i].temperature_c);
        assert.equal(r.sensor.ecUsCm, sent[i].ec_us_cm);
      }
      // Each reading after the first was taken in the cell of the goal that led there.
      for (let i = 1; i < mine.length; i++) {
        assert.deepEqual(mine[i].cell, p.goals[i - 1].waypoint, `${p.name}'s reading ${i + 1} is in its waypoint cell`);
      }
      assert.deepEqual(p.phone.errors, [], `${p.name}'s page threw no error`);
    }

    // --- The dashboard shows both people, the readings and the map -----------------------
    await dashboard.waitForFunction(([n, each]) => document.querySelectorAll('#agents tbody tr').length === 2
      && document.querySelectorAll('#readings tbody tr').length === n
      && [...document.querySelectorAll('#agents tbody tr')].every((r) => r.cells[5].textContent === String(each)),
    [all.length, ROUNDS + 1]);
    const agentRows = await dashboard.$$eval('#agents tbody tr', (rows) => rows.map((r) => [...r.cells].map((c) => c.textContent)));
    assert.deepEqual(agentRows.map((r) => r[0]).sort(), ['Ana', 'Ben']);
    for (const row of agentRows) {
      assert.match(row[2], /s ago$/, 'last seen');
      assert.match(row[3], /^\d+\.\d m$/, 'GPS accuracy');
      assert.equal(row[5], String(ROUNDS + 1), 'readings per person');
    }
    const lastMap = await h.waitFor('the map of every reading', async () => {
      const m = await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/map`);
      return m.status === 200 && Number(m.body.measurementCount) === all.length ? m.body : null;
    });
    await dashboard.waitForFunction((v) => Number(document.getElementById('map').dataset.mapVersion) >= v
      && document.getElementById('p-version').textContent === String(v), Number(lastMap.version));
    const painted = await dashboard.evaluate(() => {
      const c = document.getElementById('map');
      const px = c.getContext('2d').getImageData(c.width / 2, c.height / 2, 1, 1).data;
      return [...px];
    });
    assert.notDeepEqual(painted.slice(0, 3), [244, 244, 244], 'the map is painted, not the empty background');
    assert.equal(await dashboard.textContent('#p-readings'), String(all.length));
    assert.notEqual(await dashboard.textContent('#p-cells'), '–');
    await h.shot(dashboard, 'dashboard-estimate');
    await dashboard.check('input[name=layer][value=variance]');
    await dashboard.waitForFunction(() => document.getElementById('map-caption').textContent.startsWith('Uncertainty: ± kriging standard deviation'));
    await h.shot(dashboard, 'dashboard-variance');
    const csv = (await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/export.csv`)).body;
    const href = await dashboard.getAttribute('#export-csv', 'href');
    assert.equal((await h.api(base, 'GET', href)).body, csv, 'the export button downloads the session CSV');
    assert.deepEqual(dashboardErrors, []);

    // The phone's map shows the latest version too, and its layer toggle works.
    const ana = people[0].phone.page;
    await ana.evaluate(() => document.getElementById('details').scrollIntoView());
    await ana.waitForFunction((v) => Number(document.getElementById('map').dataset.mapVersion) >= v, Number(lastMap.version));
    await h.shot(ana, 'phone-walking-full');
    await ana.check('input[name=layer][value=variance]');
    await ana.waitForFunction(() => document.getElementById('map-caption').textContent.startsWith('Uncertainty: ± kriging standard deviation'));
  });
});
