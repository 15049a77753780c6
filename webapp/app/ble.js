// @ts-check
// The sensor over Web Bluetooth: the Nordic UART Service of docs/sensor-protocol.md.
// The protocol itself (lines, ids, timeouts, parsing) is lib/sensor-protocol.js; this file
// only finds the device, opens GATT and wires notifications and writes to it.

import {
  NUS_SERVICE,
  NUS_RX,
  NUS_TX,
  PROTOCOL_VERSION,
  SensorClient,
  ProtocolError,
} from '../lib/sensor-protocol.js';

export function bluetoothAvailable(nav = navigator) {
  return Boolean(nav.bluetooth && typeof nav.bluetooth.requestDevice === 'function');
}

export class BleSensor {
  /**
   * @param {object} o
   * @param {Bluetooth} [o.bluetooth]
   * @param {(status: string, detail?: string) => void} [o.onStatus]
   *   'connecting', 'connected', 'disconnected', 'error'
   */
  constructor({ bluetooth = navigator.bluetooth, onStatus = () => {} } = {}) {
    this.bluetooth = bluetooth;
    this.onStatus = onStatus;
    this.device = null;
    this.rx = null;
    this.tx = null;
    this.client = null;
    this.info = null;
    this.onValue = (event) => this.client?.onNotification(event.target.value);
    this.onGone = () => {
      this.client?.onDisconnect();
      this.rx = null;
      this.tx = null;
      this.onStatus('disconnected', this.device?.name ?? '');
    };
  }

  get connected() {
    return Boolean(this.device?.gatt?.connected && this.tx);
  }

  /** Shows the browser's device chooser (needs a tap), then opens the sensor. */
  async choose() {
    const device = await this.bluetooth.requestDevice({ filters: [{ services: [NUS_SERVICE] }] });
    if (this.device && this.device !== device) this.forget();
    this.device = device;
    device.addEventListener('gattserverdisconnected', this.onGone);
    return this.open();
  }

  /** (Re)opens GATT on the chosen device; no chooser. */
  async open() {
    if (!this.device) throw new ProtocolError('disconnected', 'No sensor chosen yet.');
    this.onStatus('connecting', this.device.name ?? '');
    try {
      const server = await this.device.gatt.connect();
      const service = await server.getPrimaryService(NUS_SERVICE);
      this.rx = await service.getCharacteristic(NUS_RX);
      const tx = await service.getCharacteristic(NUS_TX);
      this.client = new SensorClient({ write: (bytes) => this._write(bytes) });
      tx.removeEventListener('characteristicvaluechanged', this.onValue);
      tx.addEventListener('characteristicvaluechanged', this.onValue);
      // The sensor's session starts with the subscription: requests written before it are
      // dropped by the firmware, so nothing is written until this resolves.
      await tx.startNotifications();
      this.tx = tx;
      const pong = await this.client.request('PING');
      if (pong.protocol !== PROTOCOL_VERSION) {
        throw new ProtocolError(
          'protocol',
          `The sensor speaks protocol ${pong.protocol}; this app speaks ${PROTOCOL_VERSION}. Update one of them.`,
        );
      }
      this.info = await this.client.request('INFO');
      this.onStatus('connected', this.info.ok ? this.info.sensor_id : (this.device.name ?? ''));
      return this.info;
    } catch (error) {
      this.onStatus('error', error?.message ?? String(error));
      throw error;
    }
  }

  _write(bytes) {
    const rx = this.rx;
    if (!rx) return Promise.reject(new Error('not connected'));
    if (rx.properties?.write && typeof rx.writeValueWithResponse === 'function')
      return rx.writeValueWithResponse(bytes);
    if (typeof rx.writeValueWithoutResponse === 'function')
      return rx.writeValueWithoutResponse(bytes);
    return rx.writeValue(bytes);
  }

  /** One READ; reconnects first when the link dropped (walking away and back). */
  async read() {
    if (!this.connected) await this.open();
    return this.client.request('READ');
  }

  forget() {
    if (this.device) {
      this.device.removeEventListener('gattserverdisconnected', this.onGone);
      if (this.device.gatt?.connected) this.device.gatt.disconnect();
    }
    this.client?.onDisconnect();
    this.device = null;
    this.rx = null;
    this.tx = null;
    this.info = null;
    this.onStatus('disconnected', '');
  }
}
