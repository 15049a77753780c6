// Every field lib/proto.js reads from a gateway message exists in the gateway's API
// (idl/api/v1/bionic_api.proto), under its proto3 JSON name: a field renamed or dropped there
// cannot leave the pages reading a field that is always missing.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const here = path.dirname(fileURLToPath(import.meta.url));
const protoText = readFileSync(path.join(here, '../../idl/api/v1/bionic_api.proto'), 'utf8');
const libText = readFileSync(path.join(here, '../lib/proto.js'), 'utf8');

/** lower_snake → lowerCamel, as proto3 JSON names fields. */
const jsonName = (field) => field.replace(/_([a-z0-9])/g, (_, c) => c.toUpperCase());

/** Every field name of every message, as proto3 JSON writes it. */
function apiFields(text) {
  const names = new Set();
  const withoutComments = text.replace(/\/\/.*$/gm, '');
  for (const m of withoutComments.matchAll(
    /^\s*(?:optional\s+|repeated\s+)?[\w.]+\s+(\w+)\s*=\s*\d+\s*;/gm,
  )) {
    names.add(jsonName(m[1]));
  }
  return names;
}

/** Per exported reader of proto.js: the fields it reads from its message parameter. */
function fieldsRead(text) {
  const reads = [];
  const fns = [...text.matchAll(/^export function (\w+)\((\w+)[^)]*\) \{$/gm)];
  for (let i = 0; i < fns.length; i += 1) {
    const [, name, param] = fns[i];
    const body = text.slice(fns[i].index, i + 1 < fns.length ? fns[i + 1].index : text.length);
    for (const m of body.matchAll(new RegExp(`\\b${param}\\??\\.(\\w+)`, 'g'))) {
      reads.push({ reader: name, field: m[1] });
    }
  }
  return reads;
}

test('the API has the fields its readers know of', () => {
  const fields = apiFields(protoText);
  assert.ok(fields.has('readingsMax') && fields.has('sessionId'), 'the proto parsed');
  // num(value) and newerGoal(current, candidate) read no message of their own.
  const reads = fieldsRead(libText).filter((r) => !['num', 'newerGoal'].includes(r.reader));
  assert.ok(reads.length > 60, `only ${reads.length} reads found`);
  const unknown = reads.filter((r) => !fields.has(r.field)).map((r) => `${r.reader}: ${r.field}`);
  assert.deepEqual(unknown, []);
});

test('a field missing from the API is caught', () => {
  const fields = apiFields(protoText.replace(/uint32 readings_max = 22;/, ''));
  const reads = fieldsRead(libText);
  assert.ok(reads.some((r) => r.field === 'readingsMax' && !fields.has(r.field)));
});
