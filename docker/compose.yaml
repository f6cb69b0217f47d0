# SkeletonLab server with its store in a named volume and an auth file.
#
#   docker compose -f docker/compose.yaml build
#   docker compose -f docker/compose.yaml run --rm skeletonlab \
#       add-user alice --auth-file /etc/skeletonlab/users     # prints alice's token once
#   docker compose -f docker/compose.yaml up -d
#   SKELETONLAB_TOKEN=<token> skeletonlab --server 127.0.0.1:50051 list
#
# The first add-user creates the auth file; the server refuses to start
# without it (it never runs open on a network address), so add a user first.
# Users added or removed later take effect within a second, without a restart.
#
# The profile "cluster": PostgreSQL and two server instances sharing it
# (docs/instances.md), on the host's loopback ports 50061 and 50062:
#
#   export SKELETONLAB_PG_PASSWORD=<a password of your choice>
#   docker compose -f docker/compose.yaml --profile cluster up -d \
#       postgres skeletonlab-1 skeletonlab-2
#   SKELETONLAB_TOKEN=<token> skeletonlab \
#       --server ipv4:127.0.0.1:50061,127.0.0.1:50062 list
#
# Both instances read the same auth file (the volume skeletonlab-users).
name: skeletonlab

services:
  skeletonlab:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: skeletonlab:latest
    command:
      - --listen=0.0.0.0:50051
      - --data-dir=/var/lib/skeletonlab/data
      - --auth-file=/etc/skeletonlab/users
      - --sync=full
      # TLS: put server.pem, server.key (readable by uid 10001), the CA that
      # signed them (ca.pem) and, for client certificates, clients-ca.pem
      # into docker/tls/, then uncomment these, the ./tls volume below and
      # the health check:
      # - --tls-cert=/etc/skeletonlab/tls/server.pem
      # - --tls-key=/etc/skeletonlab/tls/server.key
      # - --tls-client-ca=/etc/skeletonlab/tls/clients-ca.pem
    # The host's loopback only: publish it further once TLS is on.
    ports:
      - "127.0.0.1:50051:50051"
    volumes:
      - skeletonlab-data:/var/lib/skeletonlab
      - skeletonlab-users:/etc/skeletonlab
      # - ./tls:/etc/skeletonlab/tls:ro
    # The image's health check is `skeletonlab health` on 127.0.0.1:50051. With
    # TLS it has to trust the server's CA and match its certificate's name
    # (and, with client certificates, add --tls-cert and --tls-key):
    # healthcheck:
    #   test: ["CMD", "skeletonlab", "--tls-ca", "/etc/skeletonlab/tls/ca.pem",
    #          "--tls-server-name", "skeletonlab.example.org", "health"]
    stop_grace_period: 15s
    restart: unless-stopped
    read_only: true
    tmpfs: [/tmp]
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]

  # --- profile cluster ---------------------------------------------------
  postgres:
    profiles: [cluster]
    image: postgres:15-bookworm
    environment:
      POSTGRES_DB: skeletonlab
      POSTGRES_USER: skeletonlab
      POSTGRES_PASSWORD: ${SKELETONLAB_PG_PASSWORD:?set SKELETONLAB_PG_PASSWORD}
    # The database's own user, no root, no capabilities; only the instances
    # reach it (no published port).
    user: "999:999"
    volumes:
      - skeletonlab-pg:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "skeletonlab", "-d", "skeletonlab"]
      interval: 5s
      timeout: 5s
      retries: 10
    stop_grace_period: 30s
    restart: unless-stopped
    read_only: true
    tmpfs: [/tmp, /var/run/postgresql]
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]

  skeletonlab-1: &instance
    profiles: [cluster]
    image: skeletonlab:latest
    depends_on:
      postgres:
        condition: service_healthy
    # libpq reads the password from PGPASSWORD: it is in no URI and no log.
    environment:
      PGPASSWORD: ${SKELETONLAB_PG_PASSWORD:?set SKELETONLAB_PG_PASSWORD}
    command:
      - --listen=0.0.0.0:50051
      - --advertise=skeletonlab-1:50051
      - --store=postgresql://skeletonlab@postgres:5432/skeletonlab
      - --auth-file=/etc/skeletonlab/users
    ports:
      - "127.0.0.1:50061:50051"
    volumes:
      - skeletonlab-users:/etc/skeletonlab
    stop_grace_period: 15s
    restart: unless-stopped
    read_only: true
    tmpfs: [/tmp]
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]

  skeletonlab-2:
    <<: *instance
    command:
      - --listen=0.0.0.0:50051
      - --advertise=skeletonlab-2:50051
      - --store=postgresql://skeletonlab@postgres:5432/skeletonlab
      - --auth-file=/etc/skeletonlab/users
    ports:
      - "127.0.0.1:50062:50051"

volumes:
  skeletonlab-data:
  skeletonlab-users:
  skeletonlab-pg:
