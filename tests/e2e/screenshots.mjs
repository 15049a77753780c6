// Screenshots for docs/field-guide.md: three phones in a session with a few readings, the phone
// page at 390 × 844 and the dashboard at 1366 × 768. Not a test: run it by hand after changing
// the pages, on its own DDS domain (189), through /work/tools/isolated or on a quiet machine:
//
//   node tests/e2e/screenshots.mjs build/release/bin/bionic build/release/bin/bionic-sensor-sim \
//     --prefix after --out docs/images
//
// BIONIC_WEBAPP_DIR serves another copy of the web app (the "before" pictures were taken from
// the unchanged pages that way).

import path from 'node:path';
import * as h from './harness.mjs';

const args = process.argv.slice(4);
const option = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : dflt;
};
const PREFIX = option('--prefix', 'after');
const OUT = path.resolve(option('--out', 'docs/images'));
const DOMAIN = 189;
const ORIGIN = { latDeg: 40.7636, lonDeg: -74.1721 };
const CELL_M = 10;
const at = (col, row) => h.fromLocal(ORIGIN, { eastM: (col + 0.5) * CELL_M, northM: (row + 0.5) * CELL_M });

async function main() {
  h.checkPrerequisites();
  const scratch = h.scratchDir('shots');
  const processes = h.startServices({ domain: DOMAIN, store: `${scratch.dir}/store.sqlite` });
  let browser = null;
  try {
    const gateway = await h.startGateway({ domain: DOMAIN, dataDir: `${scratch.dir}/gateway` });
    processes.push(gateway);
    await h.waitHealthy(gateway.base);
    const created = await h.api(gateway.base, 'POST', '/api/v1/sessions', {
      name: 'Branch Brook, morning', variable: 'vwc', unit: 'm3/m3', valueMin: 0, valueMax: 0.7,
      grid: { originLatDeg: ORIGIN.latDeg, originLonDeg: ORIGIN.lonDeg, cellSizeM: CELL_M, widthCells: 12, heightCells: 12 },
      maxGpsAccuracyM: 25,
    });
    if (created.status !== 201) throw new Error(JSON.stringify(created.body));
    const joinHash = new URL(created.body.joinUrl).hash;
    const sessionId = created.body.session.sessionId;
    browser = await h.launchBrowser();
    const people = [['Ana', [[2, 3, '0.21'], [3, 3, '0.24']]], ['Ben', [[9, 8, '0.33'], [8, 8, '0.31']]], ['Carla', [[5, 10, '0.27']]]];
    const phones = [];
    for (const [name, readings] of people) {
      const phone = await h.newPhone(browser, { position: at(readings[0][0], readings[0][1]), deviceScaleFactor: 1 });
      await phone.setHeading(20);
      phone.agent = await h.joinPhone(phone, gateway.base, joinHash, name);
      for (const [col, row, value] of readings) {
        await phone.moveTo(at(col, row));
        await h.typeReading(phone.page, value);
      }
      phones.push(phone);
    }
    await h.waitFor('a kriged map of the five readings', async () => {
      const m = await h.api(gateway.base, 'GET', `/api/v1/sessions/${sessionId}/map`);
      return m.status === 200 && Number(m.body.measurementCount) >= 5 && !m.body.provisional;
    }, { timeoutMs: 60000 });
    const ana = phones[0];
    await h.waitFor('Ana\'s phone to show its next goal', async () => (await h.phoneView(ana.page)).distance !== null);
    // A few steps toward the target, so the arrow shows a walk.
    await ana.moveTo(h.step(ana.position, 200, 4));
    await ana.page.waitForTimeout(1500);
    await ana.page.screenshot({ path: path.join(OUT, `${PREFIX}-phone.png`) });
    // Inside the target cell (the pages from before this change have no such state to show).
    if (PREFIX !== 'before') {
      const goal = (await h.api(gateway.base, 'GET', `/api/v1/sessions/${sessionId}/agents/${ana.agent.agentId}/goal`, undefined, ana.agent.agentToken)).body;
      await ana.moveTo(at(goal.waypoint.col, goal.waypoint.row));
      await ana.page.waitForFunction(() => document.getElementById('prompt').dataset.state === 'go');
      await ana.page.screenshot({ path: path.join(OUT, `${PREFIX}-phone-there.png`) });
    }

    const context = await browser.newContext({ viewport: { width: 1366, height: 768 } });
    const dashboard = await context.newPage();
    await dashboard.goto(h.dashboardUrl(gateway.base, { session: sessionId }));
    await dashboard.waitForFunction(() => Number(document.getElementById('map').dataset.mapVersion) > 0);
    await dashboard.waitForTimeout(1500);
    await dashboard.screenshot({ path: path.join(OUT, `${PREFIX}-dashboard.png`) });
    console.log(`wrote the ${PREFIX}-*.png pictures in ${OUT}`);
  } finally {
    if (browser) await browser.close();
    for (const p of processes.reverse()) await p.stop();
    scratch.remove();
  }
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
