// A real field: the dashboard creates the session from a GeoJSON file with the field's
// boundary and a pond as a no-go area; the planner never sends the phone into the pond or out
// of the boundary, and the map masks them; the GeoTIFF export opens in GDAL at the right place
// and the readings export names the person, the variable, the unit and the session. Then the
// session ends from the dashboard: the phone on it is told, the old QR link says so, nothing
// more is taken or assigned, and the recorder marks it ended. Domain 183.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import { promisify } from 'node:util';
import * as h from './harness.mjs';
import { openDashboard, sessionCreated, withSystem } from './scenario.mjs';
import { fieldTransform, MAP_MARGINS, OBSTACLE_RGBA } from '../../webapp/lib/map-view.js';

const run = promisify(execFile);
const DOMAIN = 183;
const ORIGIN = { latDeg: 40.7636, lonDeg: -74.1721 };
const CELL_M = 10;
const at = (eastM, northM) => h.fromLocal(ORIGIN, { eastM, northM });
const ring = (points) => {
  const r = points.map(([e, n]) => { const p = at(e, n); return [p.lonDeg, p.latDeg]; });
  return [[...r, r[0]]];
};
// 120 m × 100 m with the north-east corner cut off; a pond of 30 m × 25 m inside.
const FIELD = {
  type: 'FeatureCollection',
  features: [
    { type: 'Feature', properties: { role: 'boundary', name: 'Branch Brook meadow' },
      geometry: { type: 'Polygon', coordinates: ring([[0, 0], [120, 0], [120, 70], [60, 100], [0, 100]]) } },
    { type: 'Feature', properties: { role: 'nogo', name: 'pond' },
      geometry: { type: 'Polygon', coordinates: ring([[40, 30], [70, 30], [70, 55], [40, 55]]) } },
  ],
};
const POND = [];
for (let col = 4; col <= 6; col++) for (let row = 3; row <= 5; row++) POND.push({ col, row });
const key = (c) => `${c.col},${c.row}`;

test('a field from GeoJSON with a no-go area, GIS exports, and the end of the session', { timeout: 200000 }, async (t) => {
  await withSystem('field', { domain: DOMAIN }, async ({ scratch, store, base, browser }) => {
    // --- The dashboard creates the session from the file ------------------------------------
    const { page: dashboard, errors: dashboardErrors } = await openDashboard(browser, base, { viewport: { width: 1366, height: 768 } });
    await dashboard.waitForSelector('#create:not([hidden])');
    await dashboard.fill('input[name=name]', 'e2e field shape');
    await dashboard.fill('input[name=cellSizeM]', String(CELL_M));
    await dashboard.check('input[name=placement][value=shape]');
    await dashboard.setInputFiles('#field-file', { name: 'meadow.geojson', mimeType: 'application/geo+json', buffer: Buffer.from(JSON.stringify(FIELD)) });
    await dashboard.waitForFunction(() => document.getElementById('field-summary').textContent.startsWith('meadow.geojson'));
    // Before creating, the form shows the size the boundary gives, not its 15 × 15 default.
    const preview = await dashboard.evaluate(() => ({
      width: document.querySelector('input[name=widthCells]').value,
      height: document.querySelector('input[name=heightCells]').value,
      summary: document.getElementById('field-summary').textContent,
    }));
    assert.deepEqual([preview.width, preview.height], ['12', '10'], preview.summary);
    assert.match(preview.summary, /120 m × 100 m, so 12 × 10 cells of 10 m/);
    await dashboard.click('#btn-create');
    const { joinHash, sessionId, session } = await sessionCreated(dashboard, base);
    assert.equal(session.grid.widthCells, 12);
    assert.equal(session.grid.heightCells, 10);
    const offset = h.toLocal(ORIGIN, { latDeg: session.grid.originLatDeg, lonDeg: session.grid.originLonDeg });
    assert.ok(Math.hypot(offset.eastM, offset.northM) < 0.05, `the grid starts at the boundary's south-west corner (${JSON.stringify(offset)})`);
    const obstacles = new Set(session.obstacles.map(key));
    for (const c of POND) assert.ok(obstacles.has(key(c)), `pond cell ${key(c)} is an obstacle`);
    assert.ok(obstacles.has('11,9') && obstacles.has('10,9'), 'the cut-off corner is outside the boundary');
    for (const free of ['0,0', '3,4', '7,4', '5,9', '11,6', '5,2', '5,6']) assert.ok(!obstacles.has(free), `cell ${free} is free`);
    t.diagnostic(`grid 12 × 10 with ${obstacles.size} obstacle cells`);

    // A polygon that is not closed is refused with the reason.
    const bad = await h.api(base, 'POST', '/api/v1/sessions', { name: 'broken', cellSizeM: 10, fieldGeojson: '{"type":"FeatureCollection","features":[]}' });
    assert.equal(bad.status, 400);
    assert.match(bad.body.error, /exactly one polygon with "role": "boundary"/);

    // --- A phone walks the planner's goals --------------------------------------------------
    const phone = await h.newPhone(browser, { position: at(15, 15) });
    await phone.setHeading(90);
    const agent = await h.joinPhone(phone, base, joinHash, 'Ana');
    const { page } = phone;
    const apiGoal = async () => {
      const r = await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/agents/${agent.agentId}/goal`, undefined, agent.agentToken);
      return r.status === 200 ? r.body : null;
    };
    const goals = [];
    const values = ['0.20', '0.24', '0.31', '0.28', '0.35'];
    for (const [i, value] of values.entries()) {
      const id = await h.typeReading(page, value);
      const goal = await h.waitFor(`the goal for reading ${i + 1}`, async () => {
        const g = await apiGoal();
        return g?.forReadingId === id ? g : null;
      });
      goals.push(goal);
      const waypointCentre = at((goal.waypoint.col + 0.5) * CELL_M, (goal.waypoint.row + 0.5) * CELL_M);
      await phone.moveTo(waypointCentre);
      await page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'go');
    }
    for (const g of goals) {
      for (const c of [g.waypoint, g.goal, ...g.route]) {
        assert.ok(!obstacles.has(key(c)), `goal ${g.seq} leads through obstacle cell ${key(c)}`);
      }
    }

    // A person standing outside the field has no cell in the people table (it said "0, 0").
    const outsider = await h.newPhone(browser, { position: at(-60, 15) });
    await h.joinPhone(outsider, base, joinHash, 'Ben');
    await dashboard.waitForFunction(() => [...document.getElementById('agents').tBodies[0].rows]
      .some((tr) => tr.cells[0].textContent.includes('Ben') && tr.cells[4].textContent === 'outside'));
    const cells = await dashboard.evaluate(() => [...document.getElementById('agents').tBodies[0].rows]
      .map((tr) => tr.cells[4].textContent));
    assert.ok(!cells.includes('0, 0'), `nobody stands in cell 0, 0 (${cells.join(' | ')})`);

    // The dashboard's map masks the pond and the cut-off corner.
    const map = await h.waitFor('the kriged map of five readings', async () => {
      const m = await h.api(base, 'GET', `/api/v1/sessions/${sessionId}/map`);
      return m.status === 200 && Number(m.body.measurementCount) === values.length && !m.body.provisional ? m.body : null;
    }, { timeoutMs: 60000 });
    await dashboard.waitForFunction((v) => Number(document.getElementById('map').dataset.mapVersion) >= v, Number(map.version));
    const pixelAt = (cell, fx = 0.25, fy = 0.25) => dashboard.evaluate((c) => {
      const canvas = document.getElementById('map');
      return [...canvas.getContext('2d').getImageData(Math.round(c.x), Math.round(c.y), 1, 1).data];
    }, cellPoint(cell, fx, fy));
    function cellPoint(cell, fx, fy) {
      const tr = fieldTransform(session.grid, 640, 640, MAP_MARGINS);
      const centre = tr.cellCentrePx(cell);
      return { x: centre.x + (fx - 0.5) * tr.cellPx, y: centre.y + (fy - 0.5) * tr.cellPx };
    }
    for (const c of [{ col: 5, row: 4 }, { col: 10, row: 9 }]) {
      assert.deepEqual((await pixelAt(c)).slice(0, 3), OBSTACLE_RGBA.slice(0, 3), `cell ${key(c)} is drawn as an obstacle`);
    }
    assert.notDeepEqual((await pixelAt({ col: 2, row: 2 })).slice(0, 3), OBSTACLE_RGBA.slice(0, 3), 'a free cell shows the estimate');
    await h.shot(dashboard, 'dashboard-field-shape');

    // --- Exports ------------------------------------------------------------------------------
    const day = new Date(Number(session.createdUnixMs)).toISOString().slice(0, 10);
    const tif = await fetch(`${base}/api/v1/sessions/${sessionId}/export.tif`, { headers: h.laptopHeaders(base) });
    assert.equal(tif.status, 200);
    assert.equal(tif.headers.get('content-disposition'), `attachment; filename="e2e-field-shape_${day}_map.tif"`);
    const tifPath = `${scratch.dir}/map.tif`;
    writeFileSync(tifPath, Buffer.from(await tif.arrayBuffer()));
    const info = JSON.parse((await run('gdalinfo', ['-json', tifPath])).stdout);
    assert.equal(info.driverShortName, 'GTiff');
    assert.deepEqual(info.size, [12, 10]);
    const close = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol, `${what}: ${a} vs ${b}`);
    close(info.cornerCoordinates.lowerLeft[0], 0, 1e-6, 'lower-left x');
    close(info.cornerCoordinates.lowerLeft[1], 0, 1e-6, 'lower-left y');
    close(info.cornerCoordinates.upperRight[0], 12 * CELL_M, 1e-6, 'upper-right x');
    close(info.cornerCoordinates.upperRight[1], 10 * CELL_M, 1e-6, 'upper-right y');
    assert.match(info.coordinateSystem.wkt, /Azimuthal.Equidistant/i);
    // In WGS84, the lower-left corner is the grid's origin and the upper-right is 120 m east and
    // 100 m north of it (gdalinfo's wgs84Extent: upper-left, lower-left, lower-right, upper-right).
    const [, ll, , ur] = info.wgs84Extent.coordinates[0];
    close(ll[0], session.grid.originLonDeg, 1e-7, 'lower-left longitude');
    close(ll[1], session.grid.originLatDeg, 1e-7, 'lower-left latitude');
    const urExpected = h.fromLocal({ latDeg: session.grid.originLatDeg, lonDeg: session.grid.originLonDeg }, { eastM: 120, northM: 100 });
    close(ur[0], urExpected.lonDeg, 2e-6, 'upper-right longitude');
    close(ur[1], urExpected.latDeg, 2e-6, 'upper-right latitude');
    assert.deepEqual(info.bands.map((b) => b.description), ['vwc estimate', 'vwc standard deviation']);
    assert.ok(info.bands.every((b) => b.noDataValue === -9999 && b.unit === 'm3/m3'), JSON.stringify(info.bands));
    const pond = (await run('gdallocationinfo', ['-valonly', '-geoloc', tifPath, '55', '45'])).stdout.trim().split('\n');
    assert.deepEqual(pond.map(Number), [-9999, -9999], 'the pond is NoData in both bands');
    const meadow = (await run('gdallocationinfo', ['-valonly', '-geoloc', tifPath, '15', '15'])).stdout.trim().split('\n').map(Number);
    assert.ok(meadow[0] > 0.15 && meadow[0] < 0.4 && meadow[1] >= 0, `an estimate and a deviation where Ana measured: ${meadow}`);

    // The same from the recorder's store, from the command line.
    const cliTif = `${scratch.dir}/cli.tif`;
    await h.waitFor('the recorder to hold a map', async () => {
      try {
        await run(h.BIONIC, ['export', '--store', store, '--session', sessionId, '--format', 'geotiff', '--out', cliTif]);
        return true;
      } catch {
        return false;
      }
    });
    const cliInfo = JSON.parse((await run('gdalinfo', ['-json', cliTif])).stdout);
    assert.deepEqual(cliInfo.size, [12, 10]);
    assert.deepEqual(cliInfo.cornerCoordinates, info.cornerCoordinates);
    assert.deepEqual(cliInfo.wgs84Extent, info.wgs84Extent);

    const csvResponse = await fetch(`${base}/api/v1/sessions/${sessionId}/export.csv`, { headers: h.laptopHeaders(base) });
    assert.equal(csvResponse.headers.get('content-disposition'), `attachment; filename="e2e-field-shape_${day}.csv"`);
    const [header, ...rows] = (await csvResponse.text()).trim().split('\n');
    const columns = header.split(',');
    for (const [column, expected] of [['session_name', 'e2e field shape'], ['person', 'Ana'], ['variable', 'vwc'], ['unit', 'm3/m3']]) {
      const i = columns.indexOf(column);
      assert.ok(i >= 0, `${column} in ${header}`);
      assert.ok(rows.every((r) => r.split(',')[i] === expected), `${column} is ${expected} in every row`);
    }
    assert.equal(rows.length, values.length);

    // The readings as a GeoPackage and the map as a cloud-optimised GeoTIFF, both in the
    // GeoTIFF's CRS (gdalsrsinfo's PROJ strings), each point where its reading was taken.
    const proj = async (file) => (await run('gdalsrsinfo', ['-o', 'proj4', file])).stdout.replace(/'/g, '').trim();
    const gpkg = await fetch(`${base}/api/v1/sessions/${sessionId}/export.gpkg`, { headers: h.laptopHeaders(base) });
    assert.equal(gpkg.status, 200);
    assert.equal(gpkg.headers.get('content-disposition'), `attachment; filename="e2e-field-shape_${day}.gpkg"`);
    const gpkgPath = `${scratch.dir}/readings.gpkg`;
    writeFileSync(gpkgPath, Buffer.from(await gpkg.arrayBuffer()));
    const layer = (await run('ogrinfo', ['-so', gpkgPath, 'readings'])).stdout;
    assert.match(layer, new RegExp(`^Feature Count: ${values.length}$`, 'm'));
    assert.match(layer, /^Geometry: Point$/m);
    assert.equal(await proj(gpkgPath), await proj(tifPath));
    const cog = await fetch(`${base}/api/v1/sessions/${sessionId}/export.tif?layout=cog`, { headers: h.laptopHeaders(base) });
    assert.equal(cog.status, 200);
    assert.equal(cog.headers.get('content-disposition'), `attachment; filename="e2e-field-shape_${day}_map_cog.tif"`);
    const cogPath = `${scratch.dir}/map_cog.tif`;
    writeFileSync(cogPath, Buffer.from(await cog.arrayBuffer()));
    const cogInfo = JSON.parse((await run('gdalinfo', ['-json', cogPath])).stdout);
    assert.equal(cogInfo.metadata.IMAGE_STRUCTURE.LAYOUT, 'COG');
    assert.deepEqual(cogInfo.cornerCoordinates, info.cornerCoordinates);
    assert.equal(await proj(cogPath), await proj(tifPath));
    const badLayout = await fetch(`${base}/api/v1/sessions/${sessionId}/export.tif?layout=jpeg`, { headers: h.laptopHeaders(base) });
    assert.equal(badLayout.status, 400);
    assert.match((await badLayout.json()).error, /layout must be plain or cog/);

    // --- The end ------------------------------------------------------------------------------
    const goalBefore = await apiGoal();
    await dashboard.click('#btn-end');
    await dashboard.click('#btn-end-yes');
    await dashboard.waitForSelector('#s-state:not([hidden])');
    assert.match(await dashboard.textContent('#s-state'), /^Ended at /);
    assert.equal(await dashboard.isHidden('#qr-box'), true, 'no QR code of an ended session');
    await dashboard.waitForFunction(() => / · ended$/.test(document.querySelector('#session-select option').textContent));
    // It is listed with the ended sessions, with its exports; Delete… asks first, and "Keep it"
    // keeps it.
    await dashboard.waitForSelector('#ended:not([hidden]) #ended-list tbody tr');
    const endedRow = await dashboard.evaluate(() => {
      const tr = document.querySelector('#ended-list tbody tr');
      return { name: tr.cells[0].textContent, readings: tr.cells[3].textContent, links: [...tr.querySelectorAll('a')].map((a) => a.dataset.kind) };
    });
    assert.deepEqual(endedRow, { name: 'e2e field shape', readings: String(values.length), links: ['csv', 'geojson', 'gpkg', 'tif', 'cog'] });
    await dashboard.click('#ended-list [data-action=delete]');
    await dashboard.waitForFunction(() => /for good\?/.test(document.querySelector('#ended-list .confirm-row')?.textContent ?? ''));
    assert.equal(await dashboard.evaluate(() => document.activeElement.dataset.action), 'delete-no', 'the safe answer has the focus');
    await dashboard.click('#ended-list [data-action=delete-no]');
    await dashboard.waitForFunction(() => !document.querySelector('#ended-list .confirm-row'));
    assert.equal((await h.api(base, 'GET', `/api/v1/sessions/${sessionId}`)).status, 200, 'kept');
    // The progress badge says so too (it said "live": the event stream still was).
    await dashboard.waitForFunction(() => document.getElementById('link').textContent === 'ended');
    await page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'ended');
    assert.equal((await h.phoneView(page)).promptText, 'This session has ended. Thank you!');
    assert.equal(await page.isDisabled('#btn-manual'), true);
    await h.shot(page, 'phone-ended');
    const ended = (await h.api(base, 'GET', `/api/v1/sessions/${sessionId}`)).body;
    assert.equal(ended.active, false);
    const endedAt = Number(ended.endedUnixMs);

    // The old QR link says so, before and after a name is typed.
    const late = await h.newPhone(browser, { position: at(15, 15) });
    await late.page.goto(`${base}/app/${joinHash}`);
    await late.page.waitForFunction(() => /This session ended at/.test(document.getElementById('join-error').textContent));
    assert.equal(await late.page.isDisabled('#join-button'), true);
    const joinToken = new URLSearchParams(joinHash.slice(1)).get('t');
    const refused = await h.api(base, 'POST', `/api/v1/sessions/${sessionId}/agents`, { displayName: 'Late' }, joinToken);
    assert.equal(refused.status, 410);
    assert.match(refused.body.error, /this session has ended/);
    const fix = { latDeg: at(15, 15).latDeg, lonDeg: at(15, 15).lonDeg, accuracyM: 3 };
    const state = await h.api(base, 'POST', `/api/v1/sessions/${sessionId}/agents/${agent.agentId}/state`, { fix, stampUnixMs: String(Date.now()) }, agent.agentToken);
    assert.equal(state.status, 410);
    const after = await h.api(base, 'POST', `/api/v1/sessions/${sessionId}/measurements`,
      { readingId: 'late-1', takenUnixMs: String(endedAt + 1), fix, value: 0.3, source: 'manual' }, agent.agentToken);
    assert.equal(after.status, 410, 'a reading taken after the end is refused');
    // One taken before the end, still in an outbox, is kept.
    const before = await h.api(base, 'POST', `/api/v1/sessions/${sessionId}/measurements`,
      { readingId: 'early-1', takenUnixMs: String(endedAt - 1000), fix, value: 0.3, source: 'manual' }, agent.agentToken);
    assert.equal(before.status, 201, JSON.stringify(before.body));

    // The recorder marks the session ended, and has the late-sent reading.
    await h.waitFor('the recorder to store the session as ended', async () => {
      const { stdout } = await run('sqlite3', [store, `SELECT active FROM sessions WHERE session_id = '${sessionId}'`]);
      return stdout.trim() === '0';
    });
    await h.waitFor('the journal to be acknowledged', async () => Number((await h.api(base, 'GET', '/healthz')).body.journalPending) === 0);
    // No goal was issued since the end, for that reading or anything else.
    const goalAfter = await apiGoal();
    assert.equal(goalAfter.seq, goalBefore.seq, 'no new goal after the end');
    assert.deepEqual(dashboardErrors, []);
    assert.deepEqual(phone.errors, []);
  });
});
