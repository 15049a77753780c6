#!/usr/bin/env python3
"""The license, notice and citation files say what the repository and its binary are.

LICENSE must be the Apache License 2.0, and every file that states the project's license
(CITATION.cff, the web app's package.json and its lock file) must say Apache-2.0. CITATION.cff
must be well formed CFF 1.2 and cite the paper it implements. NOTICE must name every library
the built binary needs at run time (its ELF NEEDED entries): a new dependency fails this test
until NOTICE says under which license it comes.

    license_files_test.py BIONIC PROJECT_ROOT
"""
import json
import os
import subprocess
import sys

import yaml

PAPER = "Human-in-the-Loop Swarms: A Bionic Swarm Approach to Real-World Soil Mapping"

# Each shared library (soname without version) and the name NOTICE lists it under.
NOTICE_NAMES = {
    "libprotobuf": "Protocol Buffers",
    "libfastrtps": "Fast DDS",
    "libfastcdr": "Fast CDR",
    "libglog": "glog",
    "libcholmod": "CHOLMOD",
    "libcxsparse": "CXSparse",
    "liblapack": "LAPACK",
    "libf77blas": "BLAS",
    "libcblas": "BLAS",
    "libGeographicLib": "GeographicLib",
    "libpng16": "libpng",
    "libfftw3": "FFTW",
    "libsqlite3": "SQLite",
    "libqrencode": "libqrencode",
    "libgdal": "GDAL",
    "libicuuc": "ICU",
    "libicui18n": "ICU",
    "libcpp-httplib": "cpp-httplib",
    "libssl": "OpenSSL",
    "libcrypto": "OpenSSL",
    "libstdc++": "libstdc++",
    "libgcc_s": "libgcc",
}
# The C library and the loader are the system's, not a dependency to notice.
SYSTEM = {"libc", "libm", "ld-linux-x86-64", "libpthread", "libdl", "librt"}


def needed(binary):
    out = subprocess.run(["readelf", "-d", binary], capture_output=True, text=True, check=True)
    names = []
    for line in out.stdout.splitlines():
        if "(NEEDED)" in line:
            names.append(line.split("[", 1)[1].rstrip("]"))
    return names


def main():
    binary, root = sys.argv[1], sys.argv[2]
    problems = []

    with open(os.path.join(root, "LICENSE")) as f:
        license_text = f.read()
    if "Apache License" not in license_text or "Version 2.0, January 2004" not in license_text:
        problems.append("LICENSE is not the Apache License 2.0")

    with open(os.path.join(root, "CITATION.cff")) as f:
        cff = yaml.safe_load(f)
    for key in ("cff-version", "message", "title", "authors", "type", "license"):
        if key not in cff:
            problems.append(f"CITATION.cff has no {key}")
    if str(cff.get("cff-version")) != "1.2.0":
        problems.append(f"CITATION.cff: cff-version {cff.get('cff-version')!r}, expected 1.2.0")
    if cff.get("license") != "Apache-2.0":
        problems.append(f"CITATION.cff: license {cff.get('license')!r}, expected Apache-2.0")
    preferred = cff.get("preferred-citation") or {}
    if preferred.get("title") != PAPER:
        problems.append("CITATION.cff: preferred-citation is not the paper")
    for person in list(cff.get("authors") or []) + list(preferred.get("authors") or []):
        if not (person.get("name") or person.get("family-names")):
            problems.append(f"CITATION.cff: an author without a name: {person}")

    for name in ("webapp/package.json", "webapp/package-lock.json"):
        with open(os.path.join(root, name)) as f:
            data = json.load(f)
        declared = data.get("license") if name.endswith("package.json") else \
            data.get("packages", {}).get("", {}).get("license")
        if declared != "Apache-2.0":
            problems.append(f"{name}: license {declared!r}, expected Apache-2.0")

    with open(os.path.join(root, "NOTICE")) as f:
        notice = f.read()
    libraries = needed(binary)
    if not libraries:
        problems.append(f"{binary} needs no shared library: is it the built binary?")
    for soname in libraries:
        stem = soname.split(".so")[0]
        if stem in SYSTEM:
            continue
        listed = NOTICE_NAMES.get(stem)
        if listed is None:
            problems.append(f"{soname}: a new run-time dependency; say in NOTICE under which "
                            "license it comes, and add it to NOTICE_NAMES in this test")
        elif listed not in notice:
            problems.append(f"{soname}: NOTICE does not mention {listed}")

    for p in problems:
        print(p)
    print(f"{len(libraries)} libraries needed; {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
