// @ts-check
// What the phone page keeps in localStorage, and the subscriber that saves the state's parts
// worth keeping across a reload (webapp/README.md, "What the pages store").

// The agent is kept per session so that the QR link of another session joins anew, while a
// reload of this one rejoins as the same agent.
export const KEY_AGENT = (sid) => `bionic.agent.${sid}`;
export const KEY_LAST_SESSION = 'bionic.lastSession';
export const KEY_LAST_NAME = 'bionic.lastName';
export const KEY_SEQ = (sid, aid) => `bionic.seq.${sid}.${aid}`;
export const KEY_TRACK = (sid, aid) => `bionic.track.${sid}.${aid}`;
export const KEY_OUTBOX = 'bionic.outbox';
// The newest reading taken and the goal current then: no second prompt in that cell until the
// planner answers, also across a reload.
export const KEY_LAST_READING = (sid, aid) => `bionic.lastReading.${sid}.${aid}`;
// The cells of this phone's readings (phone-state.js `taken`): offline, the arrow never leads
// back to one, also after a reload.
export const KEY_TAKEN = (sid, aid) => `bionic.taken.${sid}.${aid}`;
// The name of the Bluetooth sensor last connected on this phone: the browser forgets the device
// itself at a reload, and the page then says that it must be connected again.
export const KEY_SENSOR = 'bionic.sensor';
// The last session seen, so a reload while the gateway is busy (503) still knows the grid and
// the accuracy limit, and readings can be taken into the outbox.
export const KEY_SESSION = (sid) => `bionic.session.${sid}`;

export const storage = (() => {
  try {
    const k = 'bionic.probe';
    localStorage.setItem(k, '1');
    localStorage.removeItem(k);
    return localStorage;
  } catch {
    return null; // private mode with storage disabled: the page works, reloads forget
  }
})();

export function load(key, dflt = null) {
  try {
    const t = storage?.getItem(key);
    return t === null || t === undefined ? dflt : JSON.parse(t);
  } catch {
    return dflt;
  }
}

export function save(key, value) {
  try {
    storage?.setItem(key, JSON.stringify(value));
  } catch {
    // storage full: the track and counters are a convenience; the outbox reports its own errors
  }
}

export function forget(key) {
  try {
    storage?.removeItem(key);
  } catch {
    // nothing stored to forget
  }
}

/** The next reading number of this agent in this session, kept across reloads. */
export function nextSeq(sessionId, agentId) {
  const key = KEY_SEQ(sessionId, agentId);
  const seq = (Number(load(key, 0)) || 0) + 1;
  save(key, seq);
  return seq;
}

/** Saves the agent, the session, the track, the last reading and its cells whenever they change. */
export function persist(store) {
  return store.subscribe((s, prev) => {
    const sid = s.sessionId;
    if (!sid) return;
    if (s.agent !== prev.agent) {
      if (s.agent) save(KEY_AGENT(sid), s.agent);
      else forget(KEY_AGENT(sid));
    }
    if (s.session && s.session !== prev.session) save(KEY_SESSION(sid), s.session);
    if (!s.agent) return;
    const aid = s.agent.agentId;
    if (s.track !== prev.track) save(KEY_TRACK(sid, aid), s.track);
    if (s.lastReading && s.lastReading !== prev.lastReading)
      save(KEY_LAST_READING(sid, aid), s.lastReading);
    if (s.taken !== prev.taken) save(KEY_TAKEN(sid, aid), s.taken);
  });
}
