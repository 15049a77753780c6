# One runtime image that carries every Bionic Swarm service: the bionic-swarm package (the
# `bionic` executable in /usr/bin, the web app and the Fast DDS profiles in
# /usr/share/bionic-swarm) and the container helpers in /opt/bionic/bin. Built from the repository root:
#
#   docker build -f deploy/Dockerfile -t bionic-swarm .
#   podman build --network host --build-arg BASE_IMAGE=localhost/bionic-debian:bookworm \
#     -f deploy/Dockerfile -t bionic-swarm .      (no registry: see deploy/debian-base.sh)
#
# docs/deploy.md explains how the image is run.

# Any Debian 12 image with apt: the official one where a registry is reachable, or the one
# deploy/debian-base.sh imports from debootstrap where none is.
ARG BASE_IMAGE=debian:bookworm-slim

FROM ${BASE_IMAGE} AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# What the setup reads, alone first: a code change then reuses the installed toolchain layer.
# The developers' setup (one package list), less the web app's test tools; none of it reaches
# the runtime stage.
COPY deploy/setup-debian.sh deploy/debian-packages.txt deploy/debian-packages-web-tests.txt deploy/
RUN deploy/setup-debian.sh --build-only && rm -rf /var/lib/apt/lists/*
COPY CMakeLists.txt CMakePresets.json LICENSE NOTICE CITATION.cff ./
COPY idl/ idl/
COPY services/ services/
COPY gateway/ gateway/
COPY firmware/ firmware/
COPY webapp/ webapp/
COPY deploy/ deploy/
# The package preset: portable -march (x86-64-v2), prefix /usr, no tests. The image installs the
# same .deb a laptop would, so the image and the package cannot drift apart.
RUN cmake --preset package \
 && cmake --build --preset package -- -j"$(nproc)" \
 && build/package/bin/bionic version
# The docs go into the package only: a change to them packages again without compiling.
COPY README.md ./
COPY docs/ docs/
RUN (cd build/package && cpack -G DEB -B /deb) \
 && mv /deb/bionic-swarm_*.deb /bionic-swarm.deb

FROM ${BASE_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /bionic-swarm.deb /tmp/bionic-swarm.deb
# The package pulls the libraries the binary loads (its Depends, from dpkg-shlibdeps). Beside
# it: fast-discovery-server (fastdds-tools) for deployments past one machine, sqlite3 for store
# backups and the recorder's health check, curl for the gateway's.
RUN apt-get update \
 && apt-get install -y --no-install-recommends /tmp/bionic-swarm.deb fastdds-tools sqlite3 curl \
 && rm -rf /var/lib/apt/lists/* /tmp/bionic-swarm.deb
# The services need no privileges; /data is where named volumes are mounted, created here so a
# new volume starts out owned by the service user.
RUN useradd --uid 10001 --user-group --no-create-home --home-dir /data --shell /usr/sbin/nologin bionic \
 && install -d -o bionic -g bionic -m 0750 /data /data/gateway
COPY deploy/container/ /opt/bionic/bin/
ENV PATH=/opt/bionic/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    BIONIC_DATA_DIR=/data \
    HOME=/data
USER bionic
WORKDIR /data
ENTRYPOINT ["bionic"]
CMD ["--help"]
