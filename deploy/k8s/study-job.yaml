# A nyquist study on Kubernetes: an Indexed Job whose pods render one shard
# each into a shared volume, and a Job that builds the report from it.
# Kubernetes has no dependency between Jobs, so apply them in two steps
# (kubectl apply's --selector picks the document by its label):
#   kubectl apply -f deploy/k8s/study-job.yaml -l step=shards
#   kubectl wait --for=condition=complete --timeout=48h job/nyquist-study-shards
#   kubectl apply -f deploy/k8s/study-job.yaml -l step=report
# Pod i of the Indexed Job gets JOB_COMPLETION_INDEX = i (0 … completions − 1)
# and renders shard i+1 of NYQUIST_SHARDS; completions, parallelism and
# NYQUIST_SHARDS must be the same number (the test in crates/cli checks it).
# The report fails, listing the missing renders, if any shard is incomplete.
# The image is any image with the nyquist binary at /usr/local/bin, the
# repository at /nyquist and the shared scenes at /shared (NYQUIST_SHARED,
# which the study files' $NYQUIST_SHARED/… paths resolve against); the
# volume is a ReadWriteMany claim (NFS, CephFS …) that every pod mounts.
apiVersion: batch/v1
kind: Job
metadata:
  name: nyquist-study-shards
  labels:
    app: nyquist-study
    step: shards
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimit: 4
  template:
    metadata:
      labels:
        app: nyquist-study
        step: shards
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: nyquist:latest
          workingDir: /nyquist
          env:
            - name: NYQUIST_SHARDS
              value: "16"
            - name: NYQUIST_SHARED
              value: /shared
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec nyquist study studies/seed.toml --quiet
              --shard "$((JOB_COMPLETION_INDEX + 1))/$NYQUIST_SHARDS"
              --cache /study/cache
          resources:
            requests:
              cpu: "4"
              memory: 2Gi
          volumeMounts:
            - name: study
              mountPath: /study
      volumes:
        - name: study
          persistentVolumeClaim:
            claimName: nyquist-study
---
apiVersion: batch/v1
kind: Job
metadata:
  name: nyquist-study-report
  labels:
    app: nyquist-study
    step: report
spec:
  completions: 1
  parallelism: 1
  backoffLimit: 2
  template:
    metadata:
      labels:
        app: nyquist-study
        step: report
    spec:
      restartPolicy: OnFailure
      containers:
        - name: report
          image: nyquist:latest
          workingDir: /nyquist
          env:
            - name: NYQUIST_SHARED
              value: /shared
          command: ["nyquist"]
          args:
            - study
            - studies/seed.toml
            - --quiet
            - --report-only
            - --cache
            - /study/cache
            - --output
            - /study/seed
          resources:
            requests:
              cpu: "1"
              memory: 4Gi
          volumeMounts:
            - name: study
              mountPath: /study
      volumes:
        - name: study
          persistentVolumeClaim:
            claimName: nyquist-study
