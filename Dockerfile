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
 && scripts/runtime-packages build/agmap > /runtime-packages

FROM debian:12-slim
COPY --from=build /runtime-packages /tmp/runtime-packages
RUN apt-get update \
 && xargs -a /tmp/runtime-packages apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages
COPY --from=build /src/agmap/build/agmap /usr/local/bin/agmap
RUN agmap --version
ENTRYPOINT ["agmap"]
