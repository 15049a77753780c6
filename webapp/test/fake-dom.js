// The little of the DOM the dashboard's view uses, so that its drawing runs in Node and a test
// can count what it builds: elements found by id (made on first use), new elements, children
// put in and taken out, and a table's tBodies.
export class FakeElement {
  constructor(tag, id = '') {
    this.tagName = tag.toUpperCase();
    this.id = id;
    this.childNodes = [];
    this.parent = null;
    this.dataset = {};
    this.style = {};
    this.textContent = '';
    this.className = '';
    this.hidden = false;
    this.attributes = {};
    this.body = null;
  }

  /** Element children only, as the DOM's `children`. */
  get children() {
    return this.childNodes.filter((n) => n instanceof FakeElement);
  }

  get tBodies() {
    this.body ??= new FakeElement('tbody');
    return [this.body];
  }

  get src() {
    return this.attributes.src ?? '';
  }

  set src(value) {
    this.attributes.src = String(value);
  }

  getAttribute(name) {
    return this.attributes[name] ?? null;
  }

  append(...nodes) {
    for (const n of nodes) this.insertBefore(n, null);
  }

  insertBefore(node, before) {
    if (node instanceof FakeElement) node.remove();
    const at = before === null ? -1 : this.childNodes.indexOf(before);
    if (at < 0) this.childNodes.push(node);
    else this.childNodes.splice(at, 0, node);
    if (node instanceof FakeElement) node.parent = this;
    return node;
  }

  remove() {
    if (!this.parent) return;
    this.parent.childNodes.splice(this.parent.childNodes.indexOf(this), 1);
    this.parent = null;
  }

  /** The text of the element and everything in it, as the DOM's textContent reads it. */
  get text() {
    return (
      this.textContent +
      this.childNodes.map((n) => (n instanceof FakeElement ? n.text : String(n))).join('')
    );
  }
}

/** → {byId, createElement, made}: `made` counts the elements made, by tag name. */
export function fakeDocument() {
  const byIdMap = new Map();
  const made = new Map();
  return {
    made,
    byId(id) {
      if (!byIdMap.has(id)) byIdMap.set(id, new FakeElement('div', id));
      return byIdMap.get(id);
    },
    createElement(tag) {
      made.set(tag, (made.get(tag) ?? 0) + 1);
      return new FakeElement(tag);
    },
  };
}
