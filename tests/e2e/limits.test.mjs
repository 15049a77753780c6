// The dashboard before a bound is reached: a gateway whose kriging budget has room for one
// 50 × 50 session. Once the laptop creates it, the dashboard warns that the kriging service's
// memory is nearly committed; a second session is refused with the figures, and the form says
// why. Domain 188.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';
import { openDashboard, sessionCreated, withSystem } from './scenario.mjs';

const DOMAIN = 188;
const ORIGIN = { latDeg: 40.7636, lonDeg: -74.1721 };
// A 50 × 50 session at its bound of 20,000 readings needs about 155 MiB of kriging memory
// (docs/geostatistics.md, "Capacity"): 160 MiB holds one, at more than nine tenths.
const BUDGET_MIB = 160;

async function createFromForm(dashboard, name) {
  await dashboard.fill('input[name=name]', name);
  await dashboard.fill('input[name=widthCells]', '50');
  await dashboard.fill('input[name=heightCells]', '50');
  await dashboard.fill('input[name=cellSizeM]', '4');
  await dashboard.check('input[name=placement][value=fixed]');
  await dashboard.fill('input[name=originLatDeg]', String(ORIGIN.latDeg));
  await dashboard.fill('input[name=originLonDeg]', String(ORIGIN.lonDeg));
  await dashboard.click('#btn-create');
}

test('the dashboard warns as the kriging budget fills, and a session beyond it is refused', { timeout: 90000 }, async () => {
  const options = { domain: DOMAIN, services: false, gateway: { extraArgs: ['--kriging-memory-mib', String(BUDGET_MIB)] } };
  await withSystem('limits', options, async ({ base, browser }) => {
    const before = (await h.api(base, 'GET', '/healthz')).body;
    const memory = before.limits.find((l) => l.name === 'krigingMemoryMb');
    assert.equal(memory.max, BUDGET_MIB);
    assert.equal(memory.used ?? 0, 0);

    const { page: dashboard, errors } = await openDashboard(browser, base, { viewport: { width: 1280, height: 1200 } });
    await dashboard.waitForSelector('#create:not([hidden])');
    assert.equal(await dashboard.isHidden('#limit-warning'), true, 'no warning with nothing committed');

    await createFromForm(dashboard, 'e2e the one that fits');
    const { session } = await sessionCreated(dashboard, base);
    assert.equal(session.readingsMax, 20000);

    // The warning comes with the next health poll.
    await dashboard.waitForFunction(() => !document.getElementById('limit-warning').hidden, null, { timeout: 20000 });
    const warning = await dashboard.textContent('#limit-warning');
    assert.match(warning, new RegExp(`^\\d+ of ${BUDGET_MIB} MiB of the kriging service's memory budget are committed to the sessions it keeps: a new session, or a large grid, will soon be refused\\.$`));
    const used = Number(warning.match(/^(\d+)/)[1]);
    assert.ok(used >= 0.9 * BUDGET_MIB && used < BUDGET_MIB, `${used} MiB committed`);

    // A second session does not fit: 429 with the figures, and the form shows it.
    const refused = await h.api(base, 'POST', '/api/v1/sessions', {
      name: 'e2e one too many', grid: { originLatDeg: ORIGIN.latDeg, originLonDeg: ORIGIN.lonDeg, cellSizeM: 4, widthCells: 50, heightCells: 50 },
    });
    assert.equal(refused.status, 429);
    assert.match(refused.body.error, /the kriging service's memory is committed to the sessions it keeps: a grid of 2500 cells needs up to \d+ MiB, and \d+ of its 160 MiB are free/);
    await dashboard.click('#btn-new');
    await dashboard.waitForSelector('#create:not([hidden])', { timeout: 10000 });
    await createFromForm(dashboard, 'e2e one too many');
    await dashboard.waitForFunction(() => document.getElementById('create-error').textContent.includes('memory is committed'), null, { timeout: 10000 });
    assert.match(await dashboard.textContent('#create-error'), /^The gateway refused: the kriging service's memory is committed/);
    assert.deepEqual(errors, []);
  });
});
