# The vergence server image: built with the project's own scripts, run with only its runtime
# libraries, as a non-root user in the video and dialout groups. Build from the repository root:
#   docker build -f docker/Dockerfile -t vergence:latest .                                  # lean
#   docker build -f docker/Dockerfile --build-arg VERGENCE_VIDEOIO=ON -t vergence:videoio .
# or `make image` / `make image-videoio`, or docker/compose.yaml (profiles "sim" and
# "hardware"); see docs/deployment.md.

# OFF (the default, the lean image): V4L2 devices and http:// MJPEG cameras, read by the server
# itself. ON: also rtsp://, https:// and video-file cameras through OpenCV's videoio, whose
# runtime package brings FFmpeg, GStreamer, GDAL and ~178 packages (~314 MB) more.
ARG VERGENCE_VIDEOIO=OFF

# ---- build: the same dependency script and CMake build that CI proves ----
FROM debian:bookworm AS build
ARG VERGENCE_VIDEOIO
WORKDIR /src
# The script alone first, so the package layer survives source edits.
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh --build-only && rm -rf /var/lib/apt/lists/*
COPY . .
# CMake would take "yes" or "1" as ON where the runtime stage below tests for ON: only the two.
RUN case "$VERGENCE_VIDEOIO" in ON|OFF) ;; *) echo "VERGENCE_VIDEOIO=$VERGENCE_VIDEOIO: ON or OFF" >&2; exit 1 ;; esac \
 && cmake -S . -B /build -DVERGENCE_WERROR=ON -DVERGENCE_BUILD_TESTS=OFF -DVERGENCE_BUILD_BENCH=OFF \
      -DVERGENCE_WITH_VIDEOIO="$VERGENCE_VIDEOIO" \
 && cmake --build /build -j"$(nproc)" \
 && bash docker/stage-install.sh /build /stage

# ---- runtime: Debian 12 again (slim: the same packages without docs and manuals) ----
FROM debian:bookworm-slim AS runtime
ARG VERGENCE_VIDEOIO
# The shared libraries vergence-server links (ldd + dpkg -S, checked by
# tests/deploy/test_staged_root.py), and opencv-data for the Haar cascades. No imgcodecs: the
# simulator reads its face with libpng/TurboJPEG (imgcodecs alone would add GDAL, proj-data and
# ~130 packages). libopencv-core406 itself brings Mesa and LLVM (through libglx0): the biggest
# part of what remains (docs/deployment.md has the figures).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libopencv-core406 \
      libopencv-imgproc406 \
      libopencv-objdetect406 \
      libopencv-calib3d406 \
      libcpp-httplib0.11 \
      libturbojpeg0 \
      libpng16-16 \
      libmosquitto1 \
      opencv-data \
 && if [ "$VERGENCE_VIDEOIO" = ON ]; then \
      apt-get install -y --no-install-recommends libopencv-videoio406; \
    fi \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/*

# video opens /dev/video*, dialout the Maestro's /dev/ttyACM*. compose.yaml adds the host's
# group ids too (group_add), since the device nodes carry the host's numbers.
# The group's id is fixed too (useradd --user-group would take the next free system id, 999):
# the docs and the state volume's owner say 10001:10001.
RUN groupadd --system --gid 10001 vergence \
 && useradd --system --uid 10001 --gid vergence --groups video,dialout \
      --no-create-home --home-dir /nonexistent --shell /usr/sbin/nologin vergence \
 && install -d -o vergence -g vergence -m 750 /var/lib/vergence
# What must outlive the container (calibration, recordings, a generated token): state.dir of
# the container's configs. compose mounts a named volume here; the rest of the root is read-only.
VOLUME /var/lib/vergence

COPY --from=build /stage/usr/local/bin/ /usr/local/bin/
COPY --from=build /stage/usr/local/share/vergence/ /usr/local/share/vergence/
COPY --from=build /stage/etc/vergence/ /etc/vergence/

USER vergence
WORKDIR /usr/local/share/vergence
# Which of the two it is, for `docker image inspect` and the tests.
LABEL org.vergence.videoio="$VERGENCE_VIDEOIO"
# The user has no home; caches (GStreamer's registry in the videoio image, ...) go to /tmp,
# which compose mounts as a tmpfs over an otherwise read-only root.
ENV XDG_CACHE_HOME=/tmp
EXPOSE 8080
# vergence-healthcheck is docker/healthcheck.sh: bash's /dev/tcp, no HTTP client in the image.
HEALTHCHECK --interval=30s --timeout=5s --start-period=30s --retries=3 \
  CMD ["/usr/local/bin/vergence-healthcheck"]
# Inside the container the server listens on every interface; compose publishes it on the
# host's 127.0.0.1 only. The port is fixed here so that EXPOSE and the health check agree.
ENTRYPOINT ["/usr/local/bin/vergence-server", "--bind", "0.0.0.0", "--port", "8080"]
CMD ["--config", "/etc/vergence/config.json"]
