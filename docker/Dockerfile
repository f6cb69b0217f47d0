# The SkeletonLab server image: skeletonlab-server and the skeletonlab CLI on
# Debian 12, running as an unprivileged user, with the store in a volume.
#
#   docker build -f docker/Dockerfile -t skeletonlab .          (from the repository root)
#   docker run -d -p 50051:50051 -v skeletonlab-data:/var/lib/skeletonlab \
#              -v skeletonlab-users:/etc/skeletonlab skeletonlab
#   docker run --rm -v skeletonlab-users:/etc/skeletonlab skeletonlab \
#              add-user alice --auth-file /etc/skeletonlab/users
#
# docker/compose.yaml does the same with named volumes; the README's
# "Security and deployment" section explains users, TLS and limits.

# ---- build: exactly the workstation set-up (scripts/setup installs the
# Debian packages with apt-get and builds with CMake and Ninja), so a tree
# that passes CI builds here. SETUP_ARGS passes CMake options through
# scripts/setup, e.g. "-DSKELETONLAB_BUILD_DESKTOP=OFF -DSKELETONLAB_BUILD_TESTS=OFF
# -DSKELETONLAB_BUILD_BENCHMARKS=OFF" for a quicker build of what the image needs.
FROM debian:12 AS build
ARG SETUP_ARGS=""
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
COPY . .
RUN BUILD_DIR=/build scripts/setup ${SETUP_ARGS}
# The two programs, and the packages of the shared libraries they load.
RUN mkdir -p /out/bin \
 && cp /build/server/skeletonlab-server /build/client/cli/skeletonlab /out/bin/ \
 && strip --strip-debug /out/bin/* \
 && docker/runtime-packages.sh /out/bin/skeletonlab-server /out/bin/skeletonlab \
      > /out/runtime-packages \
 && cat /out/runtime-packages

# ---- runtime: the programs and their libraries only.
FROM debian:12-slim
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/runtime-packages /tmp/runtime-packages
RUN apt-get update -q \
 && xargs -a /tmp/runtime-packages apt-get install -y -q --no-install-recommends \
      ca-certificates \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages
COPY --from=build /out/bin/skeletonlab-server /out/bin/skeletonlab /usr/local/bin/
# An unprivileged user owns the store (/var/lib/skeletonlab) and the auth file's
# folder (/etc/skeletonlab); both are volumes.
RUN groupadd --system --gid 10001 skeletonlab \
 && useradd --system --uid 10001 --gid skeletonlab --home-dir /var/lib/skeletonlab \
      --shell /usr/sbin/nologin skeletonlab \
 && mkdir -p /var/lib/skeletonlab /etc/skeletonlab \
 && chown skeletonlab:skeletonlab /var/lib/skeletonlab /etc/skeletonlab \
 && chmod 0750 /var/lib/skeletonlab /etc/skeletonlab
USER skeletonlab:skeletonlab
WORKDIR /var/lib/skeletonlab
VOLUME ["/var/lib/skeletonlab", "/etc/skeletonlab"]
EXPOSE 50051
# The CLI in the container talks to the server beside it; the health check
# needs no token.
ENV SKELETONLAB_SERVER=127.0.0.1:50051
HEALTHCHECK --interval=15s --timeout=5s --start-period=20s --retries=3 \
  CMD ["skeletonlab", "health"]
STOPSIGNAL SIGTERM
ENTRYPOINT ["skeletonlab-server"]
# Every call needs a token from the auth file (add-user above). The server
# re-reads the file when it changes, so users can be added while it runs.
CMD ["--listen", "0.0.0.0:50051", "--data-dir", "/var/lib/skeletonlab/data", \
     "--auth-file", "/etc/skeletonlab/users"]
