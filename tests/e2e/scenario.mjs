// The frame every scenario runs in, and what the dashboard scenarios share: the system started
// on the scenario's own DDS domain and scratch folder with a headless browser, all of it stopped
// at the end whether the scenario passed or not; when it failed, the last lines each process
// printed, which usually say why.

import * as h from './harness.mjs';

/**
 * Runs `scenario(s)` against a system of its own: recorder, kriging and planner on `domain`
 * (unless `services` is false: the gateway then runs alone and is not waited on to be healthy),
 * the gateway (`gateway`: more of h.startGateway's options) and a browser. `s` holds scratch,
 * store (the recorder's file), dataDir (the gateway's folder), gateway, base, browser and two
 * ways to hand over what the scenario starts itself, so that it is stopped too: track(child)
 * for a process (a gateway started again; → child), stopped and shown like the others, and
 * atEnd(fn) for anything else (a simulator, a proxy), run after the browser closes and before
 * the processes stop.
 */
export async function withSystem(name, { domain, services = true, gateway: gatewayOptions = {} }, scenario) {
  h.checkPrerequisites();
  const scratch = h.scratchDir(name);
  const store = `${scratch.dir}/store.sqlite`;
  const dataDir = `${scratch.dir}/gateway`;
  const processes = services ? h.startServices({ domain, store }) : [];
  const cleanups = [];
  let browser = null;
  let failed = true;
  try {
    const gateway = await h.startGateway({ domain, dataDir, ...gatewayOptions });
    processes.push(gateway);
    if (services) await h.waitHealthy(gateway.base);
    browser = await h.launchBrowser();
    await scenario({
      scratch, store, dataDir, gateway, base: gateway.base, browser,
      track: (child) => {
        processes.push(child);
        return child;
      },
      atEnd: (fn) => cleanups.push(fn),
    });
    failed = false;
  } finally {
    if (browser) await browser.close();
    for (const fn of cleanups) await fn();
    // The last started first: the gateway before the services it talks to. A process stopped
    // already (a gateway the scenario restarted) returns at once.
    for (const p of processes.reverse()) {
      await p.stop();
      if (failed) console.log(`--- ${p.name} (last lines)\n${p.output.slice(-25).join('\n')}`);
    }
    scratch.remove();
  }
}

/**
 * The dashboard at `base` in a browser context of its own (`contextOptions`: viewport, locale…),
 * with `params` in its address; → {page, errors}, errors collecting the page's uncaught
 * exceptions from the start.
 */
export async function openDashboard(browser, base, contextOptions = {}, params = {}) {
  const page = await (await browser.newContext(contextOptions)).newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(h.dashboardUrl(base, params));
  return { page, errors };
}

/**
 * After "Create session" on the dashboard: waits for the join link it shows; → {joinHash,
 * sessionId, session}, the session as the API gives it.
 */
export async function sessionCreated(dashboard, base) {
  await dashboard.waitForFunction(() => document.getElementById('join-url').textContent.includes('/app/#s='));
  const joinHash = new URL(await dashboard.textContent('#join-url')).hash;
  const sessionId = new URLSearchParams(joinHash.slice(1)).get('s');
  const session = (await h.api(base, 'GET', `/api/v1/sessions/${sessionId}`)).body;
  return { joinHash, sessionId, session };
}
