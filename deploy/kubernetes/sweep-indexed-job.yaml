# One shard of a rotorsweep sweep per completion index, one GPU each, then a merge Job.
# IMAGE: build it with deploy/kubernetes/Containerfile (the binary, the Vulkan loader,
# NVIDIA_DRIVER_CAPABILITIES=compute,graphics; the shipped sweeps in /opt/rotorsweep/sweeps).
# A pod stopped (SIGTERM) leaves no partial shard folder: its index is simply run again.
# Edit IMAGE, the sweep path and the volume, then:
#   kubectl apply -f deploy/kubernetes/sweep-indexed-job.yaml
#   kubectl wait --for=condition=complete job/rotorsweep-shards --timeout=24h
#   kubectl apply -f deploy/kubernetes/merge-job.yaml
# completions (N) and the N of --shard must agree: both are 16 here.
apiVersion: batch/v1
kind: Job
metadata:
  name: rotorsweep-shards
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2        # a failed shard is retried on its own
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: IMAGE               # built from deploy/kubernetes/Containerfile
          command: ["/bin/sh", "-c"]
          args:
            - >-
              rotorsweep run /work/sweeps/bench_10m_trimmed.toml --backend auto --quiet
              --shard ${JOB_COMPLETION_INDEX}/16
              --out /work/run/shard-${JOB_COMPLETION_INDEX}
          resources:
            limits:
              nvidia.com/gpu: 1
          volumeMounts:
            - { name: work, mountPath: /work }
      volumes:
        - name: work
          persistentVolumeClaim: { claimName: rotorsweep-work }   # ReadWriteMany
