# Merges the shard folders written by sweep-indexed-job.yaml (apply it once that Job is
# complete). merge refuses a missing, duplicated, incomplete, damaged or foreign shard.
apiVersion: batch/v1
kind: Job
metadata:
  name: rotorsweep-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: IMAGE               # built from deploy/kubernetes/Containerfile
          command: ["/bin/sh", "-c"]
          args: ["rotorsweep merge --out /work/run/merged /work/run/shard-*"]
          volumeMounts:
            - { name: work, mountPath: /work }
      volumes:
        - name: work
          persistentVolumeClaim: { claimName: rotorsweep-work }
