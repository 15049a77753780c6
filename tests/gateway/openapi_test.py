#!/usr/bin/env python3
"""docs/openapi.yaml against a running gateway, both ways.

1. Routes: every route the gateway registers (listening.json's "routes", written from the list
   every registration goes through) is described, as x-bionic-pattern of an operation of that
   method, and every described operation is registered. The check is run once more on a copy
   of the description without one path, and must then report that route.
2. Answers: a session's life over HTTP (create, join, state, readings, map, exports, events,
   tokens, end, delete), and for every operation its success and its main refusals (no
   credential, an unknown session, a bad body or parameter). Each answer's status must be the
   one expected and one the operation describes, its Content-Type one described for that
   status, and a JSON body must match the described schema (types, required fields, no field
   the schema does not name). Every operation must have been answered with a success.

The gateway, recorder, kriging and planner run as `bionic` processes on DDS domain 162, the
gateway on 127.0.0.1 only (an ephemeral port, no HTTPS listener).

    openapi_test.py BIONIC PROJECT_ROOT
"""
import copy
import http.client
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.parse

import yaml

DOMAIN = "162"
METHODS = ("get", "post", "delete", "put", "patch")


# --- The description ----------------------------------------------------------------------


def operations(spec):
    """(method, path template, operation) for every operation."""
    for path, item in spec["paths"].items():
        for method in METHODS:
            if method in item:
                yield method.upper(), path, item[method]


def route_problems(spec, routes):
    """What differs between the registered routes and the described operations."""
    described = {(m, op.get("x-bionic-pattern")) for m, _, op in operations(spec)}
    registered = {(r["method"], r["pattern"]) for r in routes}
    problems = [f"{m} {p}: registered by the gateway, not described" for m, p in
                sorted(registered - described)]
    problems += [f"{m} {p}: described, not registered by the gateway" for m, p in
                 sorted(described - registered)]
    return problems


def node_ref_parts(ref):
    assert ref.startswith("#/"), ref
    return ref[2:].split("/")


def deref(spec, node):
    while isinstance(node, dict) and "$ref" in node:
        target = spec
        for part in node_ref_parts(node["$ref"]):
            target = target[part]
        node = target
    return node


def schema_problems(spec, schema, value, where="body"):
    """A small OpenAPI 3.0 schema check: $ref, allOf, type, enum, required, properties,
    additionalProperties: false, items, nullable."""
    schema = deref(spec, schema)
    problems = []
    for part in schema.get("allOf", []):
        problems += schema_problems(spec, part, value, where)
    if value is None:
        return problems if schema.get("nullable") or not schema.get("type") else \
            problems + [f"{where}: null"]
    kind = schema.get("type")
    types = {"object": dict, "array": list, "string": str, "boolean": bool}
    if kind in types and not isinstance(value, types[kind]):
        return problems + [f"{where}: {type(value).__name__}, described as {kind}"]
    if kind in ("number", "integer") and (isinstance(value, bool) or
                                          not isinstance(value, (int, float))):
        # A non-finite double is printed as a string ("NaN"); the description says so.
        if not (kind == "number" and value in ("NaN", "Infinity", "-Infinity")):
            return problems + [f"{where}: {value!r}, described as {kind}"]
    if kind == "integer" and isinstance(value, float) and not value.is_integer():
        problems.append(f"{where}: {value!r} is not an integer")
    if "enum" in schema and value not in schema["enum"]:
        problems.append(f"{where}: {value!r} not in {schema['enum']}")
    if isinstance(value, dict):
        props = schema.get("properties", {})
        for name in schema.get("required", []):
            if name not in value:
                problems.append(f"{where}: no {name}")
        for name, v in value.items():
            if name in props:
                problems += schema_problems(spec, props[name], v, f"{where}.{name}")
            elif schema.get("additionalProperties") is False:
                problems.append(f"{where}: {name} is not described")
            elif isinstance(schema.get("additionalProperties"), dict):
                problems += schema_problems(spec, schema["additionalProperties"], v,
                                            f"{where}.{name}")
    if isinstance(value, list) and "items" in schema:
        for i, v in enumerate(value[:50]):
            problems += schema_problems(spec, schema["items"], v, f"{where}[{i}]")
    return problems


class Described:
    """Finds the operation a request goes to, by the description's own path templates."""

    def __init__(self, spec):
        self.spec = spec
        self.templates = []
        for method, path, op in operations(spec):
            if path == "/{file}":
                continue  # the catch-all, tried last
            regex = "^" + re.sub(r"\\\{[^}]+\\\}", "[^/]+", re.escape(path)) + "$"
            self.templates.append((method, re.compile(regex), op))
        self.static = spec["paths"]["/{file}"]["get"]

    def operation(self, method, path, via=None):
        if via is not None:
            return next(op for _, _, op in operations(self.spec) if op["operationId"] == via)
        for m, regex, op in self.templates:
            if m == method and regex.match(path):
                return op
        # The web app's catch-all answers the API's paths only with 404; it describes none.
        return self.static if method == "GET" and not path.startswith("/api/") else None


# --- The system ---------------------------------------------------------------------------


class System:
    def __init__(self, bionic, root, work):
        env = dict(os.environ, BIONIC_DOMAIN_ID=DOMAIN, BIONIC_DDS_LOCALHOST="1")
        self.logs = []
        self.processes = []
        store = os.path.join(work, "store.sqlite")
        for name, args in (("recorder", ["recorder", "--store", store]),
                           ("kriging", ["kriging", "--threads", "1"]),
                           ("planner", ["planner"])):
            log = open(os.path.join(work, name + ".log"), "w")
            self.logs.append(log)
            self.processes.append(subprocess.Popen([bionic] + args, env=env, stdout=log,
                                                   stderr=subprocess.STDOUT))
        self.data_dir = os.path.join(work, "gateway")
        gateway_log = os.path.join(work, "gateway.log")
        log = open(gateway_log, "w")
        self.logs.append(log)
        self.processes.append(subprocess.Popen(
            [bionic, "gateway", "--http-port", "0", "--no-https", "--data-dir",
             self.data_dir, "--webapp", os.path.join(root, "webapp"), "--admin-token",
             "admin-token-of-the-openapi-test"],
            env=env, stdout=log, stderr=subprocess.STDOUT))
        listening = os.path.join(self.data_dir, "listening.json")
        deadline = time.time() + 60
        while not os.path.exists(listening):
            if time.time() > deadline or self.processes[-1].poll() is not None:
                raise RuntimeError("the gateway did not listen:\n" + open(gateway_log).read())
            time.sleep(0.1)
        with open(listening) as f:
            self.listening = json.load(f)
        with open(os.path.join(self.data_dir, "laptop.key")) as f:
            self.laptop_key = f.read().strip()

    def stop(self):
        for p in self.processes:
            p.terminate()
        for p in self.processes:
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
        for log in self.logs:
            log.close()


class Client:
    """Requests on the loopback listener, each checked against the description."""

    def __init__(self, system, described):
        self.port = system.listening["http"]
        self.laptop = system.laptop_key
        self.described = described
        self.problems = []
        self.answered = {}  # operationId → statuses seen

    def call(self, method, path, expect, token=None, body=None, query=None, raw_body=None,
             content_type="application/json", stream=False, via=None):
        url = path + ("?" + urllib.parse.urlencode(query) if query else "")
        headers = {}
        if token:
            headers["Authorization"] = "Bearer " + token
        data = None
        if body is not None or raw_body is not None:
            data = raw_body if raw_body is not None else json.dumps(body).encode()
            headers["Content-Type"] = content_type
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=30)
        conn.request(method, url, body=data, headers=headers)
        res = conn.getresponse()
        if stream and res.status == 200:
            content = res.read1(256)  # the stream's first event; it stays open
        else:
            content = res.read()
        conn.close()
        self.check(method, path, url, expect, res.status, res.getheader("Content-Type") or "",
                   content, stream, via)
        return res.status, content

    def wait_for_ok(self, path, token, timeout_s=60):
        """Polls GET PATH (unchecked) until it answers 200, as a service's answer arrives."""
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=10)
            conn.request("GET", path, headers={"Authorization": "Bearer " + token})
            res = conn.getresponse()
            res.read()
            conn.close()
            if res.status == 200:
                return
            time.sleep(0.2)

    def check(self, method, path, url, expect, status, content_type, content, stream, via):
        what = f"{method} {url} → {status}"
        op = self.described.operation(method, path, via)
        if op is None:
            self.problems.append(f"{what}: no operation describes it")
            return
        self.answered.setdefault(op["operationId"], set()).add(status)
        if status != expect:
            self.problems.append(f"{what}, expected {expect}: {content[:200]!r}")
        response = op["responses"].get(str(status))
        if response is None:
            self.problems.append(f"{what}: {op['operationId']} does not describe {status}")
            return
        response = deref(self.described.spec, response)
        media = content_type.split(";")[0].strip()
        # Compared without parameters (charset): the description names them, httplib may not.
        described_media = {k.split(";")[0].strip(): v for k, v in
                           response.get("content", {}).items()}
        if not described_media:
            if content:
                self.problems.append(f"{what}: a body, but {status} is described without one")
            return
        if media not in described_media:
            self.problems.append(f"{what}: Content-Type {media}, described "
                                 f"{sorted(described_media)}")
            return
        if media == "application/json" and not stream:
            try:
                value = json.loads(content)
            except ValueError:
                self.problems.append(f"{what}: not JSON: {content[:120]!r}")
                return
            schema = described_media[media].get("schema", {})
            for p in schema_problems(self.described.spec, schema, value)[:5]:
                self.problems.append(f"{what}: {p}")


# --- The scenario -------------------------------------------------------------------------

LAT, LON = 40.7636, -74.1721


def fix(east_m, north_m):
    # Metres to degrees near the origin: enough for points inside a 150 m field.
    return {"latDeg": LAT + north_m / 111_000.0,
            "lonDeg": LON + east_m / (111_000.0 * 0.7578), "accuracyM": 3.0}


def run_scenario(c, system):
    """Every operation's success and main refusals, in a session's order of life."""
    S = "/api/v1/sessions"
    laptop = system.laptop_key
    c.call("GET", "/healthz", 200)
    c.call("GET", "/api/v1/strategies", 200)
    c.call("GET", "/index.html", 200)
    c.call("GET", "/no-such-page.html", 404)
    # An API path no route has falls to the web app's catch-all, which answers it 404.
    c.call("GET", "/api/v1/no-such-endpoint", 404, token=laptop, via="getStaticFile")

    c.call("POST", S, 401, body={"name": "x"})
    c.call("POST", S, 400, token=laptop, raw_body=b"{not json")
    c.call("POST", S, 400, token=laptop, body={"name": "x", "widthCells": 0})
    status, body = c.call("POST", S, 201, token=laptop, body={
        "name": "OpenAPI field", "variable": "vwc", "unit": "m3/m3",
        "grid": {"originLatDeg": LAT, "originLonDeg": LON, "cellSizeM": 10,
                 "widthCells": 15, "heightCells": 15}})
    created = json.loads(body)
    sid = created["session"]["sessionId"]
    join = created["joinToken"]
    c.call("GET", S, 200, token=laptop)
    c.call("GET", S, 401)
    c.call("GET", f"{S}/{sid}", 200, token=join)
    c.call("GET", f"{S}/{sid}", 401)
    c.call("GET", f"{S}/no-such-session", 404, token=laptop)
    c.call("GET", f"{S}/{sid}/qr.svg", 200, token=laptop)
    c.call("GET", f"{S}/{sid}/qr.svg", 401)

    c.call("POST", f"{S}/{sid}/agents", 401, body={"displayName": "Ana"})
    c.call("POST", f"{S}/{sid}/agents", 400, token=join, body={})
    status, body = c.call("POST", f"{S}/{sid}/agents", 201, token=join,
                          body={"displayName": "Ana"})
    joined = json.loads(body)
    agent, agent_token = joined["agentId"], joined["agentToken"]
    c.call("POST", f"{S}/{sid}/agents", 409, token=join, body={"displayName": "Ana"})
    _, body = c.call("POST", f"{S}/{sid}/agents", 201, token=join, body={"displayName": "Ben"})
    second = json.loads(body)
    c.call("GET", f"{S}/{sid}/agents", 200, token=join)
    c.call("GET", f"{S}/{sid}/agents", 401)

    state = f"{S}/{sid}/agents/{agent}/state"
    c.call("POST", state, 401, body={"fix": fix(70, 70)})
    c.call("POST", state, 400, token=agent_token, body={"fix": {"latDeg": 0, "lonDeg": 0,
                                                                 "accuracyM": 3}})
    c.call("POST", state, 200, token=agent_token,
           body={"fix": fix(70, 70), "stampUnixMs": str(int(time.time() * 1000))})
    c.call("POST", f"{S}/{sid}/agents/{second['agentId']}/state", 403, token=agent_token,
           body={"fix": fix(70, 70)})

    readings = f"{S}/{sid}/measurements"
    c.call("POST", readings, 401, body={})
    c.call("POST", readings, 400, token=agent_token, body={"readingId": "r-bad"})
    c.call("POST", readings, 400, token=agent_token, raw_body=b'{"readingId":"a","readingId":"b"}')
    points = [(15, 15), (125, 25), (75, 75), (25, 125), (135, 135), (60, 100)]
    sent = []
    for i, (e, n) in enumerate(points):
        sent.append({"readingId": f"r-{i}", "takenUnixMs": str(int(time.time() * 1000)),
                     "fix": fix(e, n), "value": 0.1 + 0.04 * i, "source": "manual"})
        c.call("POST", readings, 201, token=agent_token, body=sent[-1])
    c.call("POST", readings, 200, token=agent_token, body=sent[0])  # a retry: a duplicate
    c.call("POST", readings, 409, token=agent_token, body={**sent[0], "value": 0.3})
    c.call("POST", readings, 422, token=agent_token, body={  # 5 km away: outside the field
        "readingId": "r-far", "takenUnixMs": str(int(time.time() * 1000)),
        "fix": fix(5000, 5000), "value": 0.2, "source": "manual"})
    c.call("GET", f"{S}/{sid}/readings", 200, token=join, query={"after": 0, "limit": 10})
    c.call("GET", f"{S}/{sid}/readings", 400, token=join, query={"limit": "many"})
    c.call("GET", f"{S}/{sid}/readings", 401)

    # The kriging service answers; the planner sends a goal.
    c.wait_for_ok(f"{S}/{sid}/map", join)
    c.call("GET", f"{S}/{sid}/map", 200, token=join)
    c.call("GET", f"{S}/{sid}/map", 401)
    c.call("GET", f"{S}/{sid}/map.png", 200, token=join)
    c.call("GET", f"{S}/{sid}/map.png", 400, token=join, query={"layer": "colour"})
    goal = f"{S}/{sid}/agents/{agent}/goal"
    c.call("GET", goal, 401)
    c.wait_for_ok(goal, agent_token)
    c.call("GET", goal, 200, token=agent_token)

    for name in ("export.csv", "export.geojson", "export.gpkg", "export.tif"):
        c.call("GET", f"{S}/{sid}/{name}", 200, token=join)
        c.call("GET", f"{S}/{sid}/{name}", 401)
    c.call("GET", f"{S}/{sid}/export.tif", 200, token=join, query={"layout": "cog"})
    c.call("GET", f"{S}/{sid}/export.tif", 400, token=join, query={"layout": "jpeg"})
    c.call("GET", f"{S}/no-such-session/export.csv", 404, token=laptop)

    c.call("GET", f"{S}/{sid}/events", 200, token=join, stream=True)
    c.call("GET", f"{S}/{sid}/events", 401)

    c.call("POST", f"{S}/{sid}/join-token", 401, body={})
    c.call("POST", f"{S}/{sid}/join-token", 403, token=join, body={})
    c.call("POST", f"{S}/{sid}/join-token", 200, token=laptop, body={})
    c.call("DELETE", f"{S}/{sid}/agents/{second['agentId']}", 401)
    c.call("DELETE", f"{S}/{sid}/agents/{second['agentId']}", 204, token=laptop)
    c.call("DELETE", f"{S}/{sid}", 409, token=laptop, query={"confirm": sid})  # still active
    c.call("POST", f"{S}/{sid}/end", 401, body={})
    c.call("POST", f"{S}/{sid}/end", 200, token=laptop, body={})
    c.call("GET", f"{S}/{sid}/events", 204, token=laptop)
    c.call("DELETE", f"{S}/{sid}", 400, token=laptop, query={"confirm": "another-id"})
    c.call("DELETE", f"{S}/{sid}", 401, query={"confirm": sid})
    c.call("DELETE", f"{S}/{sid}", 200, token=laptop, query={"confirm": sid})
    c.call("GET", f"{S}/{sid}", 404, token=laptop)


def main():
    bionic, root = sys.argv[1], sys.argv[2]
    with open(os.path.join(root, "docs", "openapi.yaml")) as f:
        spec = yaml.safe_load(f)
    problems = []
    if not str(spec.get("openapi", "")).startswith("3.0"):
        problems.append(f"openapi: {spec.get('openapi')!r}, expected 3.0.x")
    ids = [op["operationId"] for _, _, op in operations(spec)]
    if len(ids) != len(set(ids)):
        problems.append("operationIds are not unique")

    with tempfile.TemporaryDirectory(prefix="bionic_openapi_") as work:
        system = System(bionic, root, work)
        try:
            routes = system.listening.get("routes", [])
            problems += route_problems(spec, routes)
            # The check itself: without one path, it must name that path's route.
            first = next(iter(spec["paths"]))
            cut = copy.deepcopy(spec)
            del cut["paths"][first]
            missed = route_problems(cut, routes)
            if not any("not described" in p for p in missed):
                problems.append(f"removing {first} from the description went unnoticed")
            client = Client(system, Described(spec))
            run_scenario(client, system)
            problems += client.problems
            for op_id in ids:
                statuses = client.answered.get(op_id, set())
                if not any(200 <= s < 300 for s in statuses):
                    problems.append(f"{op_id}: never answered with a success ({sorted(statuses)})")
        finally:
            system.stop()
        for p in problems:
            print(p)
        print(f"{len(routes)} routes registered, {len(ids)} operations described, "
              f"{sum(len(s) for s in client.answered.values())} (operation, status) pairs "
              f"answered as described; {len(problems)} problems")
        if problems:
            print("--- gateway log ---")
            print(open(os.path.join(work, "gateway.log")).read()[-3000:])
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
