// @ts-check
// The swarm strategies the gateway offers (GET /api/v1/strategies), for the "new session"
// form. The gateway is the only authority on them: new ones appear without a new web app, so
// nothing here names a strategy; it only checks the answer's shape and turns it into options.

export const STRATEGIES_PATH = '/api/v1/strategies';

// The one option shown while the list is unknown (loading, or the gateway did not give it):
// an empty value leaves the choice to the gateway, which also checks any name sent.
export const SERVER_DEFAULT_TEXT = "the gateway's default";

const FLAGS = ['usesMap', 'singleAgent', 'external'];

/**
 * The body of GET /api/v1/strategies → {strategies: [{name, label, summary, usesMap,
 * singleAgent, external}], defaultStrategy}, in the gateway's order (it is meaningful). Flags
 * the gateway leaves out are false; a missing label is the name. `defaultStrategy` is '' when
 * the gateway names none. Throws a TypeError for an answer of another shape, so a broken list
 * is never half shown.
 */
export function parseStrategyList(json) {
  const fail = (why) => {
    throw new TypeError(`The strategy list is malformed: ${why}.`);
  };
  if (json === null || typeof json !== 'object' || Array.isArray(json)) fail('not an object');
  if (!Array.isArray(json.strategies)) fail('"strategies" is not a list');
  if (json.strategies.length === 0) fail('it names no strategy');
  const seen = new Set();
  const strategies = json.strategies.map((s, i) => {
    if (s === null || typeof s !== 'object' || Array.isArray(s))
      fail(`entry ${i} is not an object`);
    if (typeof s.name !== 'string' || s.name.trim() === '') fail(`entry ${i} has no name`);
    if (seen.has(s.name)) fail(`"${s.name}" is listed twice`);
    seen.add(s.name);
    for (const text of ['label', 'summary']) {
      if (s[text] !== undefined && typeof s[text] !== 'string')
        fail(`the ${text} of "${s.name}" is not text`);
    }
    const entry = { name: s.name, label: s.label || s.name, summary: s.summary ?? '' };
    for (const flag of FLAGS) {
      if (s[flag] !== undefined && typeof s[flag] !== 'boolean')
        fail(`"${flag}" of "${s.name}" is not true or false`);
      entry[flag] = s[flag] === true;
    }
    return entry;
  });
  const d = json.defaultStrategy;
  if (d !== undefined && d !== '' && (typeof d !== 'string' || !seen.has(d))) {
    fail('the default is not one of the strategies listed');
  }
  return { strategies, defaultStrategy: d ?? '' };
}

/** The names of a parsed list, in its order; [] when there is no list (it could not be loaded). */
export function strategyNames(list) {
  return list?.strategies?.map((s) => s.name) ?? [];
}

/**
 * The <select>'s options for a parsed list (or null: not loaded) → [{value, text, selected}].
 * `current` is the value chosen now: it stays chosen when the list still has it, since the
 * list may arrive (or be fetched again) after the person picked one; otherwise the gateway's
 * default is. Without a default an empty option comes first, so that no name the person did
 * not pick is sent.
 */
export function strategyOptions(list, { current = '' } = {}) {
  const strategies = list?.strategies ?? [];
  const blank = { value: '', text: SERVER_DEFAULT_TEXT, selected: false };
  if (strategies.length === 0) return [{ ...blank, selected: true }];
  const names = strategies.map((s) => s.name);
  const chosen = names.includes(current) ? current : (list.defaultStrategy ?? '');
  const options = strategies.map((s) => ({
    value: s.name,
    text: s.summary ? `${s.name}: ${s.summary}` : s.name,
    selected: s.name === chosen,
  }));
  return names.includes(chosen) ? options : [{ ...blank, selected: true }, ...options];
}
