#!/usr/bin/env python3
"""The compose files as docker-compose reads them, checked without a container engine.

Every deploy/docker-compose*.yml must parse (anchors and merge keys resolved), and each service
must be well formed: `environment` a mapping of scalars, `volumes` a list whose named volumes are
declared, `depends_on` naming services of the file, the programs it runs present in the image
(`bionic`, the scripts of deploy/container/, the Discovery Server), and a `bionic` command naming
a subcommand the built binary has. deploy/smoke.sh proves the files against podman; this catches
a broken file in every `./bionic test`.

    compose_files_test.py BIONIC PROJECT_ROOT
"""
import glob
import os
import subprocess
import sys

import yaml

KEYS = {"image", "build", "network_mode", "ipc", "restart", "stop_grace_period", "environment",
        "command", "entrypoint", "volumes", "healthcheck", "profiles", "depends_on", "stop_signal",
        "ports", "user", "working_dir"}


def main():
    bionic, root = sys.argv[1], sys.argv[2]
    usage = subprocess.run([bionic, "--help"], capture_output=True, text=True).stdout
    programs = {"bionic", "fast-discovery-server"} | set(os.listdir(os.path.join(root, "deploy/container")))
    problems = []
    files = sorted(glob.glob(os.path.join(root, "deploy/docker-compose*.yml")))
    if not files:
        problems.append("no deploy/docker-compose*.yml")
    for path in files:
        name = os.path.relpath(path, root)
        try:
            with open(path) as f:
                compose = yaml.safe_load(f)
        except yaml.YAMLError as e:
            problems.append(f"{name}: does not parse: {e}")
            continue
        services = compose.get("services")
        if not isinstance(services, dict) or not services:
            problems.append(f"{name}: no services")
            continue
        declared = set((compose.get("volumes") or {}).keys())
        for service, spec in services.items():
            where = f"{name}: service {service}"
            if not isinstance(spec, dict):
                problems.append(f"{where} is not a mapping")
                continue
            for key in sorted(set(spec) - KEYS):
                problems.append(f"{where}: unknown key {key!r}")
            env = spec.get("environment", {})
            if not isinstance(env, dict):
                problems.append(f"{where}: environment is not a mapping")
            else:
                for var, value in env.items():
                    if isinstance(value, (dict, list)):
                        problems.append(f"{where}: environment {var} is not a scalar")
            volumes = spec.get("volumes", [])
            if not isinstance(volumes, list) or not all(isinstance(v, str) for v in volumes):
                problems.append(f"{where}: volumes is not a list of strings")
            else:
                for v in volumes:
                    source = v.split(":")[0]
                    if not source.startswith((".", "/", "$")) and source not in declared:
                        problems.append(f"{where}: volume {source!r} is not declared")
            for dependency in spec.get("depends_on", {}) or {}:
                if dependency not in services:
                    problems.append(f"{where}: depends on unknown service {dependency!r}")
            entrypoint = spec.get("entrypoint")
            test = (spec.get("healthcheck") or {}).get("test", [])
            for program in ([entrypoint[0]] if entrypoint else []) + (test[1:2] if test[:1] == ["CMD"] else []):
                if program not in programs:
                    problems.append(f"{where}: runs {program!r}, which the image does not have")
            command = spec.get("command")
            if not entrypoint and command:
                if not isinstance(command, list) or not command:
                    problems.append(f"{where}: command is not a list")
                elif f"\n  {command[0]} " not in usage and f"\n  {command[0]}\n" not in usage:
                    problems.append(f"{where}: `bionic {command[0]}` is not a subcommand")
        print(f"{name}: {len(services)} services")
    for p in problems:
        print("FAIL:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
