// Shared machinery of the browser end-to-end tests: the real system as processes on a private
// DDS domain (recorder, kriging, planner, gateway), headless Debian Chromium through
// playwright-core, a Bluetooth sensor backed by the firmware simulator, GPS and compass
// emulation, and waiting on conditions with deadlines (never fixed sleeps).
//
// Usage: node tests/e2e/<scenario>.test.mjs <path of bionic> <path of bionic-sensor-sim>
// (ctest passes both; BIONIC_EXE / BIONIC_SENSOR_SIM work too).

import { spawn } from 'node:child_process';
import net from 'node:net';
import { createRequire } from 'node:module';
import { mkdtempSync, rmSync, existsSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import readline from 'node:readline';
import { fileURLToPath } from 'node:url';
import { fromLocal, toLocal } from '../../webapp/lib/geo.js';

const here = path.dirname(fileURLToPath(import.meta.url));
// BIONIC_WEBAPP_DIR serves another copy of the web app (the screenshots of an older version).
export const WEBAPP_DIR = process.env.BIONIC_WEBAPP_DIR ?? path.resolve(here, '../../webapp');
export const BIONIC = process.argv[2] ?? process.env.BIONIC_EXE ?? path.resolve(here, '../../build/release/bin/bionic');
export const SENSOR_SIM = process.argv[3] ?? process.env.BIONIC_SENSOR_SIM ?? path.resolve(here, '../../build/release/bin/bionic-sensor-sim');
export const CHROMIUM = process.env.BIONIC_CHROMIUM ?? '/usr/bin/chromium';

/** playwright-core from webapp/node_modules (installed by `npm ci --prefix webapp`). */
export function playwright() {
  const require = createRequire(path.join(WEBAPP_DIR, 'package.json'));
  try {
    return require('playwright-core');
  } catch {
    throw new Error(`playwright-core is not installed in ${WEBAPP_DIR}/node_modules: run \`npm ci --prefix webapp\``);
  }
}

export function checkPrerequisites() {
  for (const [what, p] of [['bionic', BIONIC], ['bionic-sensor-sim', SENSOR_SIM], ['chromium (apt-get install chromium)', CHROMIUM]]) {
    if (!existsSync(p)) throw new Error(`${what} not found at ${p}`);
  }
}

// ---------------------------------------------------------------------------------------------
// Waiting

/** Polls `probe` until it returns a truthy value; throws naming `what` after `timeoutMs`. */
export async function waitFor(what, probe, { timeoutMs = 30000, intervalMs = 100 } = {}) {
  const deadline = Date.now() + timeoutMs;
  let last;
  for (;;) {
    try {
      last = await probe();
      if (last) return last;
    } catch (error) {
      last = error;
    }
    if (Date.now() > deadline) {
      throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}${last instanceof Error ? ` (last error: ${last.message})` : ''}`);
    }
    await new Promise((r) => setTimeout(r, intervalMs));
  }
}

// ---------------------------------------------------------------------------------------------
// Processes

const children = new Set();
process.on('exit', () => {
  for (const c of children) {
    try { c.kill('SIGKILL'); } catch { /* already gone */ }
  }
});

/** A child process whose output is kept (and echoed with a prefix when BIONIC_E2E_VERBOSE). */
export class Child {
  constructor(name, command, args, env = {}, { stdin = 'ignore', captureStdout = true } = {}) {
    this.name = name;
    this.output = [];
    this.proc = spawn(command, args, { env: { ...process.env, ...env }, stdio: [stdin, 'pipe', 'pipe'] });
    children.add(this.proc);
    this.exited = new Promise((resolve) => {
      this.proc.on('exit', (code, signal) => {
        children.delete(this.proc);
        resolve({ code, signal });
      });
    });
    for (const stream of captureStdout ? [this.proc.stdout, this.proc.stderr] : [this.proc.stderr]) {
      readline.createInterface({ input: stream }).on('line', (line) => {
        this.output.push(line);
        if (this.output.length > 2000) this.output.shift();
        if (process.env.BIONIC_E2E_VERBOSE) console.log(`[${name}] ${line}`);
      });
    }
  }

  /** Waits for an output line matching `re`; returns its match. */
  waitForLine(re, timeoutMs = 30000) {
    return waitFor(`${this.name} to print ${re}`, () => {
      for (const line of this.output) {
        const m = line.match(re);
        if (m) return m;
      }
      if (this.proc.exitCode !== null) throw new Error(`${this.name} exited with ${this.proc.exitCode}:\n${this.output.slice(-20).join('\n')}`);
      return null;
    }, { timeoutMs, intervalMs: 50 });
  }

  /** SIGTERM, then SIGKILL if it has not exited within `graceMs`. */
  async stop(graceMs = 10000) {
    if (this.proc.exitCode !== null || this.proc.signalCode !== null) return this.exited;
    this.proc.kill('SIGTERM');
    const timer = setTimeout(() => this.proc.kill('SIGKILL'), graceMs);
    const result = await this.exited;
    clearTimeout(timer);
    return result;
  }
}

/** A scratch folder removed at the end (kept when BIONIC_E2E_KEEP is set, to look into). */
export function scratchDir(name) {
  const dir = mkdtempSync(path.join(tmpdir(), `bionic-e2e-${name}-`));
  return {
    dir,
    remove() {
      if (!process.env.BIONIC_E2E_KEEP) rmSync(dir, { recursive: true, force: true });
      else console.log(`kept ${dir}`);
    },
  };
}

function ddsEnv(domain) {
  return { BIONIC_DOMAIN_ID: String(domain), BIONIC_DDS_LOCALHOST: '1' };
}

/** recorder, kriging and planner on `domain`. */
export function startServices({ domain, store }) {
  const env = ddsEnv(domain);
  return [
    new Child('recorder', BIONIC, ['recorder', '--store', store], env),
    new Child('kriging', BIONIC, ['kriging', '--threads', '1'], env),
    new Child('planner', BIONIC, ['planner'], env),
  ];
}

/** The gateway; resolves once it listens, with its ports. */
export async function startGateway({ domain, dataDir, httpPort = 0, httpsPort = 0, adminToken, extraArgs = [] }) {
  const args = ['gateway', '--http-port', String(httpPort), '--https-port', String(httpsPort),
    '--data-dir', dataDir, '--webapp', WEBAPP_DIR, ...extraArgs];
  if (adminToken) args.push('--admin-token', adminToken);
  const child = new Child('gateway', BIONIC, args, ddsEnv(domain));
  const http = await child.waitForLine(/gateway: http:\/\/127\.0\.0\.1:(\d+)/);
  const https = await child.waitForLine(/gateway: https:\/\/[^:]+:(\d+)/);
  child.httpPort = Number(http[1]);
  child.httpsPort = Number(https[1]);
  child.base = `http://127.0.0.1:${child.httpPort}`;
  child.startOptions = { domain, dataDir, adminToken, extraArgs };
  // The gateway wrote it before it listened; the tests call as the laptop with it.
  child.laptopKey = readFileSync(path.join(dataDir, 'laptop.key'), 'utf8').trim();
  laptopKeys.set(child.base, child.laptopKey);
  return child;
}

/**
 * Stops `gateway` and starts it again on the same data folder and the same ports, so that pages
 * open on it stay on the same origin. With `newLaptopKey`, its laptop.key is removed first, as
 * `bionic up` does at each start: the gateway makes a new one, and api() calls with that from
 * then on. Resolves with the new gateway (the old one has exited).
 */
export async function restartGateway(gateway, { newLaptopKey = false } = {}) {
  await gateway.stop();
  const { domain, dataDir, adminToken, extraArgs } = gateway.startOptions;
  if (newLaptopKey) rmSync(path.join(dataDir, 'laptop.key'), { force: true });
  // The old process's connections may hold the ports a moment longer: try again until it binds
  // (waitFor names the last failure if it never does).
  return waitFor(`the gateway to listen again on ${gateway.httpPort} and ${gateway.httpsPort}`, async () => {
    const next = await startGateway({ domain, dataDir, httpPort: gateway.httpPort, httpsPort: gateway.httpsPort, adminToken, extraArgs });
    if (next.base !== gateway.base) throw new Error(`the gateway came back on ${next.base}, not ${gateway.base}`);
    return next;
  }, { timeoutMs: 30000, intervalMs: 200 });
}

// base → the laptop key of the gateway there: api() calls as the laptop unless given a token.
const laptopKeys = new Map();

/** Headers that make a raw fetch() call as the laptop (its key). */
export function laptopHeaders(base) {
  return { Authorization: `Bearer ${laptopKeys.get(base)}` };
}

/** The dashboard's address as `bionic up` prints it (the key in the fragment), with `params`. */
export function dashboardUrl(base, params = {}) {
  const hash = new URLSearchParams({ laptop: laptopKeys.get(base) ?? '', ...params });
  return `${base}/#${hash}`;
}

/** Waits until /healthz says every service is heard from on DDS. */
export function waitHealthy(base, timeoutMs = 30000) {
  return waitFor('the gateway to report status ok (kriging, planner, recorder seen)', async () => {
    const h = await (await fetch(`${base}/healthz`)).json();
    return h.status === 'ok' ? h : null;
  }, { timeoutMs, intervalMs: 200 });
}

/** One API call from the test: as the laptop (its key) unless `token` is given. → {status, body} */
export async function api(base, method, urlPath, body, token) {
  const headers = {};
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const credential = token || laptopKeys.get(base);
  if (credential) headers.Authorization = `Bearer ${credential}`;
  const r = await fetch(base + urlPath, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await r.text();
  let parsed = text;
  try { parsed = JSON.parse(text); } catch { /* CSV, SVG… */ }
  return { status: r.status, body: parsed };
}

/** Every reading of a session through the API's paged list. */
export async function allReadings(base, sessionId) {
  const out = [];
  let after = 0;
  for (;;) {
    const r = await api(base, 'GET', `/api/v1/sessions/${sessionId}/readings?after=${after}&limit=1000`);
    if (r.status !== 200) throw new Error(`readings list: HTTP ${r.status} ${JSON.stringify(r.body)}`);
    const page = r.body.readings ?? [];
    out.push(...page);
    if (page.length < 1000) return out;
    after = Number(r.body.nextAfter);
  }
}

// ---------------------------------------------------------------------------------------------
// Browser

// Headless Debian Chromium. Playwright gives each launch a fresh temporary profile (its own
// --user-data-dir), so no state leaks between runs.
export async function launchBrowser() {
  const { chromium } = playwright();
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      // A name for the loopback address that is not "localhost": pages opened through it are
      // not a secure context, like the plain-HTTP LAN address a phone might type.
      `--host-resolver-rules=MAP ${INSECURE_HOST} 127.0.0.1`],
  });
}

export const INSECURE_HOST = 'field-laptop.test';

/** Screenshots for people to look at, when BIONIC_E2E_SHOTS names a folder. */
export async function shot(page, name) {
  const dir = process.env.BIONIC_E2E_SHOTS;
  if (dir) await page.screenshot({ path: path.join(dir, `${name}.png`), fullPage: true });
}

/** A phone: its own context (own storage), a portrait phone viewport, GPS at `position`. */
export async function newPhone(browser, { position, accuracyM = 4, deviceScaleFactor = 2 }) {
  const context = await browser.newContext({
    viewport: { width: 390, height: 844 },
    deviceScaleFactor,
    isMobile: true,
    hasTouch: true,
    geolocation: { latitude: position.latDeg, longitude: position.lonDeg, accuracy: accuracyM },
    // The orientation sensors are permissions of their own in Chromium: without them the
    // absolute-orientation override gives events with alpha null. Headless Chromium refuses
    // the screen wake lock unless it is granted.
    permissions: ['geolocation', 'accelerometer', 'gyroscope', 'magnetometer', 'screen-wake-lock'],
  });
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (process.env.BIONIC_E2E_VERBOSE) console.log(`[page] ${m.text()}`); });
  await cdp.send('Emulation.setSensorOverrideEnabled', { enabled: true, type: 'absolute-orientation' });
  const phone = {
    context, page, cdp, errors, position, accuracyM,
    async moveTo(p, acc = phone.accuracyM) {
      phone.position = p;
      phone.accuracyM = acc;
      await context.setGeolocation({ latitude: p.latDeg, longitude: p.lonDeg, accuracy: acc });
    },
    /** Points the phone (flat, portrait) at a compass heading, degrees clockwise from north. */
    async setHeading(headingDeg) {
      // deviceorientationabsolute's alpha is the counter-clockwise rotation about the screen
      // normal from north, so heading h is alpha = 360 − h: a rotation about z by alpha.
      const alpha = ((360 - headingDeg) % 360) * Math.PI / 180;
      await cdp.send('Emulation.setSensorOverrideReadings', {
        type: 'absolute-orientation',
        reading: { quaternion: { x: 0, y: 0, z: Math.sin(alpha / 2), w: Math.cos(alpha / 2) } },
      });
    },
  };
  return phone;
}

/** A point `metres` away from `p` in direction `bearingDeg` (clockwise from north). */
export function step(p, bearingDeg, metres) {
  const b = bearingDeg * Math.PI / 180;
  return fromLocal(p, { eastM: metres * Math.sin(b), northM: metres * Math.cos(b) });
}

export { fromLocal, toLocal };

// ---------------------------------------------------------------------------------------------
// A Bluetooth sensor backed by bionic-sensor-sim

/**
 * Replaces navigator.bluetooth in the page (headless Chromium has no Web Bluetooth) by a
 * device offering the Nordic UART Service whose characteristics are bridged to Node through
 * exposed functions: writes to RX go to the simulator's stdin, each notification the simulator
 * prints (notification mode, --mtu) is dispatched on TX as a characteristicvaluechanged event.
 */
function fakeBluetooth() {
  const SERVICE = '6e400001-b5a3-f393-e0a9-e50e24dcca9e';
  const RX = '6e400002-b5a3-f393-e0a9-e50e24dcca9e';
  const TX = '6e400003-b5a3-f393-e0a9-e50e24dcca9e';
  const toBytes = (buf) => {
    const view = buf instanceof ArrayBuffer ? new Uint8Array(buf) : new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
    return Array.from(view);
  };
  class Characteristic extends EventTarget {
    constructor(uuid, service) {
      super();
      this.uuid = uuid;
      this.service = service;
      this.value = null;
      this.properties = uuid === RX
        ? { write: true, writeWithoutResponse: true, notify: false }
        : { write: false, writeWithoutResponse: false, notify: true };
    }
    async startNotifications() {
      if (this.uuid !== TX) throw new DOMException('not notifiable', 'NotSupportedError');
      await window.__bionicSensorSubscribe(true);
      return this;
    }
    async stopNotifications() {
      await window.__bionicSensorSubscribe(false);
      return this;
    }
    async writeValueWithResponse(buf) {
      if (this.uuid !== RX) throw new DOMException('not writable', 'NotSupportedError');
      if (!device.gatt.connected) throw new DOMException('GATT Server is disconnected.', 'NetworkError');
      await window.__bionicSensorWrite(toBytes(buf));
    }
    writeValueWithoutResponse(buf) { return this.writeValueWithResponse(buf); }
    writeValue(buf) { return this.writeValueWithResponse(buf); }
  }
  const service = { uuid: SERVICE, isPrimary: true };
  const rx = new Characteristic(RX, service);
  const tx = new Characteristic(TX, service);
  service.getCharacteristic = async (uuid) => {
    if (uuid === RX) return rx;
    if (uuid === TX) return tx;
    throw new DOMException(`No Characteristics matching UUID ${uuid} found in Service.`, 'NotFoundError');
  };
  const server = {
    connected: false,
    async getPrimaryService(uuid) {
      if (uuid !== SERVICE) throw new DOMException(`No Services matching UUID ${uuid} found in Device.`, 'NotFoundError');
      return service;
    },
  };
  const device = new EventTarget();
  device.id = 'sim-device';
  device.name = 'Bionic TEROS-12';
  device.gatt = {
    device,
    get connected() { return server.connected; },
    async connect() {
      server.connected = true;
      server.device = device;
      return server;
    },
    disconnect() {
      if (!server.connected) return;
      server.connected = false;
      window.__bionicSensorSubscribe(false);
      device.dispatchEvent(new Event('gattserverdisconnected'));
    },
  };
  window.__bionicSensorNotify = (payload) => {
    const bytes = new TextEncoder().encode(payload);
    tx.value = new DataView(bytes.buffer);
    tx.dispatchEvent(new Event('characteristicvaluechanged'));
  };
  window.__bionicSensorDevice = device;
  const bluetooth = {
    async getAvailability() { return true; },
    async requestDevice(options) {
      const services = (options?.filters ?? []).flatMap((f) => f.services ?? []);
      window.__bionicRequestDeviceOptions = JSON.parse(JSON.stringify(options));
      if (!services.includes(SERVICE)) throw new DOMException('User cancelled the requestDevice() chooser.', 'NotFoundError');
      return device;
    },
  };
  Object.defineProperty(Navigator.prototype, 'bluetooth', { configurable: true, get: () => bluetooth });
}

export class SimSensor {
  /** @param {string[]} args flags of bionic-sensor-sim (--mtu is added) */
  constructor(name, args, mtu = 23) {
    // Requests go to its stdin; its stdout carries one notification per line.
    this.child = new Child(name, SENSOR_SIM, ['--mtu', String(mtu), ...args], {}, { stdin: 'pipe', captureStdout: false });
    this.proc = this.child.proc;
    this.subscribed = false;
    this.requests = [];
    this.notifications = 0;
    this.droppedWrites = 0;
    this.page = null;
    this.pendingRequest = '';
    this.responses = [];  // every response line the simulator sent, parsed
    let pendingResponse = '';
    readline.createInterface({ input: this.proc.stdout }).on('line', (line) => {
      const payload = JSON.parse(line);
      this.notifications += 1;
      pendingResponse += payload;
      if (pendingResponse.endsWith('\n')) {
        this.responses.push(JSON.parse(pendingResponse));
        pendingResponse = '';
      }
      if (!this.subscribed || !this.page) return;  // nobody listens: the firmware sends to no one
      this.page.evaluate((p) => window.__bionicSensorNotify(p), payload).catch(() => {});
    });
  }

  async attach(page) {
    this.page = page;
    await page.addInitScript(fakeBluetooth);
    await page.exposeFunction('__bionicSensorSubscribe', (on) => { this.subscribed = Boolean(on); });
    await page.exposeFunction('__bionicSensorWrite', (bytes) => {
      // The firmware drops what is written before the phone subscribes (sensor-protocol.md §1).
      if (!this.subscribed) {
        this.droppedWrites += 1;
        return;
      }
      const text = Buffer.from(bytes).toString('latin1');
      this.pendingRequest += text;
      let lf;
      while ((lf = this.pendingRequest.indexOf('\n')) >= 0) {
        this.requests.push(this.pendingRequest.slice(0, lf));
        this.pendingRequest = this.pendingRequest.slice(lf + 1);
      }
      this.proc.stdin.write(Buffer.from(bytes));
    });
  }

  /** The READ responses, in order. */
  readings() {
    return this.responses.filter((r) => r.type === 'reading');
  }

  async stop() {
    this.proc.stdin.end();
    return this.child.exited;
  }
}

// ---------------------------------------------------------------------------------------------
// What a person does with the phone page

/** Opens the join link on the phone, types a name, joins; → {agentId, agentToken}. */
export async function joinPhone(phone, base, joinHash, name) {
  const { page } = phone;
  await page.goto(`${base}/app/${joinHash}`);
  await page.waitForSelector('#join:not([hidden])');
  await page.fill('#join-name', name);
  await page.click('#join-button');
  await page.waitForSelector('#field:not([hidden])');
  const sessionId = new URLSearchParams(joinHash.slice(1)).get('s');
  return page.evaluate((sid) => JSON.parse(localStorage.getItem(`bionic.agent.${sid}`)), sessionId);
}

/** What the phone shows: arrow, prompt, gate, outbox. */
export function phoneView(page) {
  return page.evaluate(() => {
    const arrow = document.getElementById('arrow');
    const num = (v) => (v === undefined ? null : Number(v));
    const outbox = JSON.parse(localStorage.getItem('bionic.outbox') ?? '{"items":[],"sent":[]}');
    return {
      angle: num(arrow.dataset.angle),
      bearing: num(arrow.dataset.bearing),
      distance: num(arrow.dataset.distance),
      prompt: document.getElementById('prompt').dataset.state,
      promptText: document.getElementById('prompt').textContent,
      promptColour: getComputedStyle(document.getElementById('prompt')).backgroundColor,
      target: document.getElementById('target').textContent,
      gate: document.getElementById('gate').dataset.code,
      gateText: document.getElementById('gate').textContent,
      readDisabled: document.getElementById('btn-read').disabled,
      notice: document.getElementById('notice').textContent,
      link: document.getElementById('st-link').textContent,
      compass: document.getElementById('st-compass').textContent,
      agent: document.getElementById('me-agent').textContent,
      pending: outbox.items.filter((i) => i.state === 'pending'),
      rejected: outbox.items.filter((i) => i.state === 'rejected'),
      sent: outbox.sent,
    };
  });
}

// ---------------------------------------------------------------------------------------------
// A network that swallows packets

/**
 * A TCP relay in front of the gateway that can go silent the way Wi-Fi out of range does: no
 * reset, no refusal, nothing delivered in either direction (connections made meanwhile are
 * accepted but get nothing through). When it recovers, what was held flows on, as TCP
 * retransmission would deliver it.
 */
export class SwallowingProxy {
  constructor(targetPort) {
    this.targetPort = targetPort;
    this.swallowing = false;
    this.links = new Set();  // {from, to, held: Buffer[]} per direction
    this.server = net.createServer((client) => {
      const upstream = net.connect(targetPort, '127.0.0.1');
      for (const [from, to] of [[client, upstream], [upstream, client]]) {
        const link = { from, to, held: [] };
        this.links.add(link);
        // By hand rather than pipe(): pipe() resumes a paused socket by itself.
        from.on('data', (chunk) => {
          if (this.swallowing) link.held.push(chunk);
          else to.write(chunk);
        });
        from.on('end', () => { if (!this.swallowing) to.end(); else link.ended = true; });
        from.on('error', () => to.destroy());
        from.on('close', () => {
          this.links.delete(link);
          if (!this.swallowing) to.destroy();
        });
      }
    });
  }

  /** Listens on a free loopback port; resolves with it. */
  listen() {
    return new Promise((resolve) => {
      this.server.listen(0, '127.0.0.1', () => {
        this.port = this.server.address().port;
        resolve(this.port);
      });
    });
  }

  /** Holds (true) or delivers (false) all traffic; what was held is delivered in order. */
  swallow(on) {
    this.swallowing = on;
    if (on) return;
    for (const link of this.links) {
      for (const chunk of link.held) link.to.write(chunk);
      link.held = [];
      if (link.ended) link.to.end();
    }
  }

  close() {
    for (const link of this.links) link.from.destroy();
    return new Promise((resolve) => this.server.close(() => resolve()));
  }
}

/** Types a value through "Type value" on the phone; → the new reading's id. */
export async function typeReading(page, value) {
  const before = await page.evaluate(() => {
    const o = JSON.parse(localStorage.getItem('bionic.outbox') ?? '{"items":[],"sent":[]}');
    return [...o.items, ...o.sent].map((i) => i.readingId);
  });
  await page.waitForFunction(() => !document.getElementById('btn-manual').disabled);
  await page.click('#btn-manual');
  await page.waitForSelector('#manual[open]');
  await page.fill('#manual-value', value);
  await page.click('#manual-save');
  await page.waitForFunction(() => !document.getElementById('manual').open);
  const after = await page.evaluate(() => {
    const o = JSON.parse(localStorage.getItem('bionic.outbox') ?? '{"items":[],"sent":[]}');
    return [...o.items, ...o.sent].map((i) => i.readingId);
  });
  const added = after.filter((id) => !before.includes(id));
  if (added.length !== 1) throw new Error(`expected one new reading in the outbox, found ${added}`);
  return added[0];
}

/** axe-core on a page: the violations of impact serious or critical (WCAG 2.x A/AA rules). */
export async function seriousA11yViolations(page) {
  const require = createRequire(path.join(WEBAPP_DIR, 'package.json'));
  const { AxeBuilder } = require('@axe-core/playwright');
  const results = await new AxeBuilder({ page }).withTags(['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa']).analyze();
  return results.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.id} (${v.impact}): ${v.help} — ${v.nodes.map((n) => n.target.join(' ')).slice(0, 5).join(', ')}`);
}
