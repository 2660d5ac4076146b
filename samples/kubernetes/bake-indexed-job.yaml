# agmap on Kubernetes: an Indexed Job whose pods each run one shard of a batch manifest.
# Kubernetes gives pod i JOB_COMPLETION_INDEX=i; `agmap batch --shard auto` reads it and the
# shard count from AGMAP_SHARD_COUNT, which must equal `completions` (keep the two together).
# The manifest, the assets, the outputs and the cache live on one volume every pod mounts (a
# ReadWriteMany claim: NFS, CephFS, a cloud file store), at /data here. The image is the
# Dockerfile at the repository's root:
#   docker build -t registry.example.com/agmap:latest . && docker push registry.example.com/agmap:latest
#   kubectl apply -f samples/kubernetes/bake-indexed-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/agmap-bake
# then, in any pod that mounts the volume (exit code 0 only if every job of the manifest succeeded):
#   agmap batch-report /data/reports/all.json /data/reports/shard-*.json
apiVersion: batch/v1
kind: Job
metadata:
  name: agmap-bake
  labels:
    app.kubernetes.io/name: agmap
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  # A pod that fails (a job of its shard failed: exit code 1) is retried; its finished jobs are
  # skipped or copied from the cache on the retry, so a retry costs only what failed.
  backoffLimit: 8
  template:
    metadata:
      labels:
        app.kubernetes.io/name: agmap
    spec:
      restartPolicy: Never
      containers:
        - name: agmap
          image: registry.example.com/agmap:latest
          env:
            - name: AGMAP_SHARD_COUNT
              value: "4"
            - name: AGMAP_DATA
              value: /data
          command:
            - /bin/sh
            - -c
            - >-
              mkdir -p "$AGMAP_DATA/reports" &&
              exec agmap batch "$AGMAP_DATA/jobs.json" --shard auto --jobs 2
              --cache "$AGMAP_DATA/cache"
              --report "$AGMAP_DATA/reports/shard-$JOB_COMPLETION_INDEX.json"
          resources:
            requests:
              cpu: "2"
              memory: 4Gi
            limits:
              memory: 8Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: agmap-data
