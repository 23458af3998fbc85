# A batch run over the remesh-server replicas: `remesh-client batch` remeshes every mesh file
# of /data/in into /data/out, 8 jobs at a time, through the headless Service (the client
# balances its calls over every ready pod and sends a failed attempt to another one).
#
# Not listed in kustomization.yaml on purpose: a Job would run again on every
# `kubectl apply -k`. Run it on its own:
#   kubectl apply -f docker/k8s/batch-job.yaml
#   kubectl logs -f job/remesh-batch
# Put the inputs on the volume first (e.g. `kubectl cp` into a pod that mounts it). A failed
# pod is restarted (restartPolicy OnFailure, up to backoffLimit): the rerun reads
# /data/out/manifest.jsonl and resumes, finished and refused inputs are not submitted again.
# To run another batch, delete the Job first (`kubectl delete job remesh-batch`).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: remesh-batch-data
  labels:
    app.kubernetes.io/name: remesh-batch
    app.kubernetes.io/part-of: remesh
spec:
  accessModes: [ReadWriteOnce]
  resources:
    requests:
      storage: 20Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: remesh-batch
  labels:
    app.kubernetes.io/name: remesh-batch
    app.kubernetes.io/component: batch
    app.kubernetes.io/part-of: remesh
spec:
  backoffLimit: 3
  # Finished Jobs (and their pods' logs) are removed a day later.
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: remesh-batch
        app.kubernetes.io/component: batch
        app.kubernetes.io/part-of: remesh
    spec:
      restartPolicy: OnFailure
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        # The volume's files belong to the image's group, so that uid 10001 can write them.
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: remesh-batch
          image: registry.example.com/remesh/remesh-server:0.1.0   # the Deployment's image
          imagePullPolicy: IfNotPresent
          # The image's entrypoint starts the server; run the client instead.
          command: ["/usr/local/bin/remesh-client"]
          args:
            - batch
            - /data/in
            - /data/out
            - --server
            - dns:///remesh-headless.$(POD_NAMESPACE).svc.cluster.local:50051
            - --jobs
            - "8"
            - --optimize
            - "5"
            - --adapt
            - --target-edge-rel
            - "1"
          env:
            # The headless Service of this namespace ($(POD_NAMESPACE) in args).
            - name: POD_NAMESPACE
              valueFrom:
                fieldRef:
                  fieldPath: metadata.namespace
          # The client reads and writes the files and waits for the servers: little CPU.
          resources:
            requests:
              cpu: 250m
              memory: 256Mi
            limits:
              cpu: "1"
              memory: 1Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: remesh-batch-data
