// @ts-check
// A small client for the gateway's JSON API (docs/api.md). It never throws on an HTTP error:
// callers get {status, body} and decide (the outbox, for one, treats statuses differently);
// it throws only when no answer arrived at all (network down, gateway stopped, timeout).

import { map as mapFromJson } from './proto.js';

export class ApiError extends Error {
  /**
   * @param {number} status
   * @param {string} message
   * @param {string} [token] the token the refused request carried ('' for none)
   */
  constructor(status, message, token = '') {
    super(message);
    this.name = 'ApiError';
    this.status = status;
    this.token = token;
  }
}

// The gateway answers in milliseconds; a request that hangs this long is on a dead network,
// and holding the outbox or the position updates behind it helps nobody.
export const REQUEST_TIMEOUT_MS = 15000;

export class Api {
  /**
   * @param {object} o
   * @param {string} [o.base] origin and prefix; '' for the page's own origin
   * @param {string} [o.token] sent as Authorization: Bearer
   * @param {Function} [o.fetch]
   * @param {number} [o.timeoutMs] how long a request may wait for its answer
   */
  constructor({
    base = '',
    token = '',
    fetch = globalThis.fetch.bind(globalThis),
    timeoutMs = REQUEST_TIMEOUT_MS,
  } = {}) {
    this.base = base;
    this.token = token;
    this.fetch = fetch;
    this.timeoutMs = timeoutMs;
  }

  withToken(token) {
    return new Api({ base: this.base, token, fetch: this.fetch, timeoutMs: this.timeoutMs });
  }

  /**
   * → {status, body, retryAfterS}. `body` is parsed JSON, or {} for an empty/non-JSON answer.
   * @param {string} method
   * @param {string} path
   * @param {object} [options]
   * @param {unknown} [options.body] sent as JSON
   * @param {string} [options.token] instead of the Api's
   * @param {string} [options.bodyText] sent as it is (JSON already), instead of `body`
   * @returns {Promise<{status: number, body: any, retryAfterS: number | undefined}>}
   */
  async request(method, path, { body, token = this.token, bodyText } = {}) {
    const headers = { Accept: 'application/json' };
    if (token) headers.Authorization = `Bearer ${token}`;
    let payload;
    if (bodyText !== undefined) payload = bodyText;
    else if (body !== undefined) payload = JSON.stringify(body);
    if (payload !== undefined) headers['Content-Type'] = 'application/json';
    const controller = typeof AbortController === 'function' ? new AbortController() : null;
    const timer = controller ? setTimeout(() => controller.abort(), this.timeoutMs) : null;
    let response;
    try {
      response = await this.fetch(this.base + path, {
        method,
        headers,
        body: payload,
        cache: 'no-store',
        signal: controller?.signal,
      });
    } finally {
      if (timer) clearTimeout(timer);
    }
    const text = await response.text();
    let parsed = {};
    if (text !== '') {
      try {
        parsed = JSON.parse(text);
      } catch {
        parsed = { error: text.slice(0, 200) };
      }
    }
    const retryAfterHeader = response.headers?.get?.('Retry-After') ?? null;
    const retryAfter = retryAfterHeader === null ? NaN : Number(retryAfterHeader);
    return {
      status: response.status,
      body: parsed,
      retryAfterS: Number.isFinite(retryAfter) ? retryAfter : undefined,
    };
  }

  /** Like request(), but resolves with the body of a 2xx and throws ApiError otherwise. */
  async json(method, path, options) {
    const r = await this.request(method, path, options);
    if (r.status < 200 || r.status >= 300) {
      // The token it carried, so that a refusal can be told apart from the key in use by the
      // time it arrives.
      throw new ApiError(
        r.status,
        r.body?.error ?? `HTTP ${r.status}`,
        options?.token ?? this.token,
      );
    }
    return r.body;
  }

  get(path, options) {
    return this.json('GET', path, options);
  }
  post(path, body, options = {}) {
    return this.json('POST', path, { ...options, body });
  }
}

/** Path of a session resource; ids are URL-encoded. */
export function sessionPath(sessionId, ...rest) {
  return [
    '/api/v1/sessions',
    encodeURIComponent(sessionId),
    ...rest.map((p) => encodeURIComponent(p)),
  ].join('/');
}

/** Whether the newest map announced (a `map` event's summary) is newer than the one shown. */
export function mapStale({ summary, map }) {
  return Boolean(summary) && (!map || map.version < summary.version);
}

/**
 * The session's map, fetched again (`tries` times at most) while it is older than the version
 * `wanted()` names: a newer one was announced while this one was on its way. → the newest map
 * fetched, or null when /map did not answer 200. Throws only when no answer arrived and no map
 * had been fetched before.
 */
export async function fetchNewestMap(api, sessionId, wanted, tries = 3) {
  let newest = null;
  for (let t = 0; t < tries; t++) {
    let r;
    try {
      r = await api.request('GET', sessionPath(sessionId, 'map'));
    } catch (error) {
      if (newest) return newest;
      throw error;
    }
    if (r.status !== 200) break;
    newest = mapFromJson(r.body);
    if (newest.version >= wanted()) break;
  }
  return newest;
}
