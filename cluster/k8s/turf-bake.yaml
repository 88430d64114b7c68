# A sharded turf bake on Kubernetes (docs/cluster.md): an Indexed Job of
# TURF_SHARDS pods, pod i tracing shard i (JOB_COMPLETION_INDEX) into a part
# on a shared volume, and a merge Job that waits for every part's manifest:
#   kubectl apply -f turf-bake.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/turf-bake-merge
# The image is any with turf installed (`cmake --install build`); change
# `image`, the claim's storage class and the preset to your cluster's. Give
# every bake its own TURF_RUN (in both Jobs): the merge takes the parts it
# finds under /work/$TURF_RUN, so a reused folder would hand it an earlier
# bake's. A pod that fails is retried (backoffLimit) and resumes the views
# its part holds; the merge gives up after activeDeadlineSeconds.
# tests/cluster_test.sh runs these containers' commands with each index.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: turf-work
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 10Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: turf-bake-shards
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: turf:latest
          env:
            - name: TURF_SHARDS
              value: "8"
            - name: TURF_WORK
              value: /work
            - name: TURF_RUN
              value: dense-1
            - name: TURF_BAKE_OPTIONS
              value: --preset dense
            - name: TURF_PROGRESS
              value: lines
          command:
            - sh
            - -c
            - >-
              exec turf bake $TURF_BAKE_OPTIONS --shard "$JOB_COMPLETION_INDEX/$TURF_SHARDS" --resume
              -o "$TURF_WORK/$TURF_RUN/parts/part_$JOB_COMPLETION_INDEX"
          resources:
            requests:
              cpu: "16"
              memory: 4Gi
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: turf-work
---
apiVersion: batch/v1
kind: Job
metadata:
  name: turf-bake-merge
spec:
  backoffLimit: 2
  activeDeadlineSeconds: 172800  # two days: the shards' budget, then it gives up
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: turf:latest
          env:
            - name: TURF_SHARDS
              value: "8"
            - name: TURF_WORK
              value: /work
            - name: TURF_RUN
              value: dense-1
            - name: TURF_PROGRESS
              value: lines
          # Waits for every part's manifest (the shards' Job may still run
          # when this one is applied), then checks and compresses them.
          command:
            - sh
            - -c
            - >-
              i=0; parts="";
              while [ $i -lt $TURF_SHARDS ]; do
              until [ -f "$TURF_WORK/$TURF_RUN/parts/part_$i/manifest.json" ]; do sleep 10; done;
              parts="$parts $TURF_WORK/$TURF_RUN/parts/part_$i"; i=$((i + 1)); done;
              exec turf bake --merge $parts -o "$TURF_WORK/$TURF_RUN/grass.btf"
          resources:
            requests:
              cpu: "4"
              memory: 8Gi
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: turf-work
