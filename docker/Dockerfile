# interpose-server (and interpose-bots) on Debian 12.
# Build:  docker build -f docker/Dockerfile -t interpose .
# Run:    docker run --rm -p 7450:7450 interpose
# Not built or run on the project's machines (no Docker engine there): it
# mirrors scripts/install-deps.sh and the CMake build exactly.

# ---- build stage ----------------------------------------------------------
FROM debian:12 AS build
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      build-essential cmake ninja-build pkg-config git ca-certificates \
      libboost-dev libboost-program-options-dev libprotobuf-dev protobuf-compiler \
      libglm-dev libspdlog-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DINTERPOSE_BUILD_TESTS=OFF -DINTERPOSE_BUILD_BENCHMARKS=OFF \
 && cmake --build /build --target interpose-server interpose-bots

# ---- runtime stage --------------------------------------------------------
FROM debian:12-slim AS runtime
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libprotobuf32 libspdlog1.10 libfmt9 libboost-program-options1.74.0 libssl3 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --no-create-home interpose
COPY --from=build /build/server/interpose-server /usr/local/bin/
COPY --from=build /build/client/interpose-bots /usr/local/bin/
USER interpose
EXPOSE 7450
# Listen on every interface inside the container; SIGTERM (docker stop) is a
# graceful shutdown.
ENTRYPOINT ["interpose-server", "--address", "0.0.0.0", "--port", "7450"]
