// @ts-check
// Getting onto the field screen: the secure-context check, the QR link's fragment, the join
// form, rejoining as the remembered agent, a new join link opened in the same tab, and leaving.
// Everything after the field screen opens is the other modules' business: `onField(api)` is
// called once, with the agent's Api.

import { Api, sessionPath } from '../lib/api.js';
import * as proto from '../lib/proto.js';
import { formatTime } from '../lib/format.js';
import { displayNameError, parseJoinFragment } from '../lib/validate.js';
import { joinLinkChange, tokenRefusedText } from '../lib/phone-state.js';
import {
  KEY_AGENT,
  KEY_LAST_NAME,
  KEY_LAST_SESSION,
  KEY_SESSION,
  KEY_TRACK,
  KEY_LAST_READING,
  KEY_TAKEN,
  load,
  save,
  forget,
} from './storage.js';

const $ = (id) => document.getElementById(id);
/** An input or button of the page (index.html has one with this id). @param {string} id */
const control = (id) => /** @type {HTMLInputElement | HTMLButtonElement} */ ($(id));

/** @typedef {import('../lib/phone-state.js').PhoneStore} PhoneStore */

/** @param {string} id the screen shown; the others are hidden */
export function show(id) {
  for (const s of ['insecure', 'welcome', 'join', 'field']) $(s).hidden = s !== id;
}

/** @param {string} text */
function welcome(text) {
  show('welcome');
  $('welcome-text').textContent = text;
}

/**
 * Decides which screen the page opens on, and joins or rejoins.
 * @param {PhoneStore} store
 * @param {{onField: (api: Api) => void}} o
 */
export function startJoin(store, { onField }) {
  wireJoinForm(store, onField);

  $('btn-leave').addEventListener('click', () => {
    if (!confirm('Leave this session on this phone? Readings not yet sent are still sent.')) return;
    store.forgotten(); // persist() forgets the stored agent
    forget(KEY_LAST_SESSION);
    location.hash = '';
    location.reload();
  });

  if (!window.isSecureContext) {
    $('insecure-url').textContent = location.href;
    show('insecure');
    return;
  }
  // A join link opened in this tab changes only the fragment: the browser loads nothing. The
  // field's parts (position posts, event stream, outbox) are bound to the session they started
  // for, so the page loads itself again and starts on the new link (the outbox is kept).
  window.addEventListener('hashchange', () => {
    const { sessionId: current, joinToken: token, agent } = store.state;
    if (
      joinLinkChange(
        { sessionId: current, joinToken: token, joined: Boolean(agent) },
        location.hash,
      ).action === 'open'
    ) {
      location.reload();
    }
  });
  const fragment = parseJoinFragment(location.hash);
  store.opened({
    sessionId: fragment.sessionId || load(KEY_LAST_SESSION, '') || '',
    joinToken: fragment.joinToken ?? '',
  });
  const { sessionId, joinToken } = store.state;
  if (!sessionId) {
    show('welcome');
    return;
  }
  const stored = load(KEY_AGENT(sessionId));
  if (stored?.agentId && stored?.agentToken) {
    store.joined(stored);
    openField(store, onField);
    return;
  }
  if (!joinToken) {
    welcome('This phone has not joined this session. Scan the QR code on the laptop again.');
    return;
  }
  showJoin(store);
}

/**
 * The join form, with the session's name, or why joining it cannot work.
 * @param {PhoneStore} store
 */
async function showJoin(store) {
  const { sessionId, joinToken } = store.state;
  show('join');
  $('join-session').textContent = sessionId;
  control('join-name').value = load(KEY_LAST_NAME, '') ?? '';
  try {
    const s = proto.session(await new Api({ token: joinToken }).get(sessionPath(sessionId)));
    $('join-session').textContent = s.name || sessionId;
    if (s.endedUnixMs) {
      // An old QR code: say so before anyone types a name.
      $('join-error').textContent =
        `This session ended at ${formatTime(s.endedUnixMs)}. Ask for the QR code of the current one.`;
      control('join-button').disabled = true;
    }
  } catch (error) {
    if (error.status === 401 || error.status === 403) {
      $('join-error').textContent = tokenRefusedText('join', error.status, error.message);
      control('join-button').disabled = true;
    } else if (error.status === 404) {
      $('join-error').textContent =
        `This link's session is not on this laptop (${error.message}). Open the newest join link from the laptop, or scan its QR code again.`;
      control('join-button').disabled = true;
    }
  }
}

/**
 * The field screen for the agent joined: the session as the gateway has it now (or as stored,
 * without an answer), then `onField(api)`.
 * @param {PhoneStore} store
 * @param {(api: Api) => void} onField
 */
async function openField(store, onField) {
  const { sessionId, agent, joinToken } = store.state;
  save(KEY_LAST_SESSION, sessionId);
  const api = new Api({ token: agent.agentToken });
  let session = store.state.session;
  try {
    session = proto.session(await api.get(sessionPath(sessionId)));
  } catch (error) {
    if (error.status === 401 || error.status === 403) {
      // The gateway no longer knows this agent (a new data directory): join again, with the
      // link's token if the laptop still knows that (showJoin says when it does not).
      store.forgotten();
      if (joinToken) {
        $('join-error').textContent = 'The laptop no longer knows this phone; join again.';
        showJoin(store);
      } else {
        welcome(tokenRefusedText('agent', error.status, error.message));
      }
      return;
    }
    if (error.status === 404) {
      welcome(`Session ${sessionId} does not exist on this laptop.`);
      return;
    }
    // No answer: carry on with what was stored; readings queue in the outbox.
    session = session ?? load(KEY_SESSION(sessionId));
  }
  show('field');
  store.fieldOpened({
    session,
    track: load(KEY_TRACK(sessionId, agent.agentId), []) ?? [],
    lastReading: load(KEY_LAST_READING(sessionId, agent.agentId), null),
    taken: load(KEY_TAKEN(sessionId, agent.agentId), []) ?? [],
  });
  $('me-name').textContent = agent.displayName ?? '';
  $('me-agent').textContent = agent.agentId;
  $('me-session').textContent = session?.name ? `${session.name} (${sessionId})` : sessionId;
  onField(api);
}

/**
 * The join form's submission: the name checked, POST …/agents, then the field screen.
 * @param {PhoneStore} store
 * @param {(api: Api) => void} onField
 */
function wireJoinForm(store, onField) {
  $('join').addEventListener('submit', async (event) => {
    event.preventDefault();
    const name = control('join-name').value.trim();
    const problem = displayNameError(name);
    $('join-error').textContent = problem ?? '';
    if (problem) return;
    control('join-button').disabled = true;
    const { sessionId, joinToken } = store.state;
    try {
      const r = await new Api({ token: joinToken }).post(sessionPath(sessionId, 'agents'), {
        displayName: name,
      });
      save(KEY_LAST_NAME, name);
      store.joined({ agentId: r.agentId, agentToken: r.agentToken, displayName: name, joinToken });
      store.sessionUpdated(proto.session(r.session));
      await openField(store, onField);
    } catch (error) {
      if (error.status === 401 || error.status === 403)
        $('join-error').textContent = tokenRefusedText('join', error.status, error.message);
      else if (error.status) $('join-error').textContent = `The laptop refused: ${error.message}`;
      else
        $('join-error').textContent =
          'The laptop does not answer. Check that this phone is on the field network.';
    } finally {
      control('join-button').disabled = false;
    }
  });
}
