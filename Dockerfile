# agmap in a container on Debian 12, built as scripts/setup builds it (install-deps, a Release
# build, the sample bake as a smoke test); the image the Kubernetes sample runs.
#   docker build -t agmap .
#   docker run --rm -v "$PWD:/data" agmap bake /data/in.glb -o /data/out.glb --source-vertex 0
FROM debian:12 AS build
# Blender and Slurm are only for the tests; the image needs neither.
ENV DEBIAN_FRONTEND=noninteractive AGMAP_WITH_BLENDER=0 AGMAP_WITH_SLURM=0
WORKDIR /src/agmap
COPY . .
RUN scripts/setup \
 && scripts/runtime-packages build/agmap build/libagmap_oiio.so > /runtime-packages

FROM debian:12-slim
COPY --from=build /runtime-packages /tmp/runtime-packages
RUN apt-get update \
 && xargs -a /tmp/runtime-packages apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages
# The installed layout: agmap finds its OpenImageIO module in ../lib/agmap/ (docs/outputs.md).
COPY --from=build /src/agmap/build/agmap /usr/local/bin/agmap
COPY --from=build /src/agmap/build/libagmap_oiio.so /usr/local/lib/agmap/libagmap_oiio.so
# Smoke test: a bake with a texture, so that the module and its libraries load.
COPY samples/duck/Duck.glb /tmp/smoke/Duck.glb
RUN agmap --version \
 && agmap bake /tmp/smoke/Duck.glb -o /tmp/smoke/out.glb --source-vertex 0 --texture /tmp/smoke/out.png \
      --texture-size 64 --quiet \
 && rm -r /tmp/smoke
ENTRYPOINT ["agmap"]
