# hfc: two stages on debian:bookworm-slim.
#   build    the same scripts/setup and CMake build as on any Debian 12 machine
#   runtime  only the programs, the configs and the runtime libraries, as a non-root user
# Build from the repository root:  docker build -f docker/Dockerfile -t hfc .

FROM debian:bookworm-slim AS build
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/setup /src/scripts/setup
RUN /src/scripts/setup
COPY . /src
WORKDIR /src
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
 && cmake --build build --target hfc_sim hfc_plant hfc_agent hfc_monitor hfc_launch

FROM debian:bookworm-slim AS runtime
ENV DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libfoonathan-memory0.7.2 libtinyxml2-9 libssl3 libsqlite3-0 \
      libspdlog1.10 libfmt9 libyaml-cpp0.7 libncursesw6 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --create-home hfc \
 && mkdir -p /runs && chown hfc /runs
COPY --from=build /src/build/bin/hfc_sim /src/build/bin/hfc_plant /src/build/bin/hfc_agent \
                  /src/build/bin/hfc_monitor /src/build/bin/hfc_launch /usr/local/bin/
# The discovery server alone, from Debian's fastdds-tools in the build stage (the package's python
# wrapper `fastdds` is not needed: hfc_launch --discovery-server runs the binary).
COPY --from=build /usr/bin/fast-discovery-server /usr/local/bin/
COPY config/ /etc/hfc/
ENV FASTDDS_DEFAULT_PROFILES_FILE=/etc/hfc/dds/hfc_profiles.xml
USER hfc
WORKDIR /runs
VOLUME ["/runs"]
# PID 1 is the hfc process itself: healthy while it runs.
HEALTHCHECK --interval=10s --timeout=3s --retries=3 CMD ["/bin/sh", "-c", "kill -0 1"]
CMD ["hfc_sim", "--config", "/etc/hfc/paper.yaml", "--out", "/runs/sim"]
