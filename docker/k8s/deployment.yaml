# remesh-server Deployment: stateless replicas (one bidi RPC per job, no shared job state).
# Needs Kubernetes >= 1.24 for the native gRPC probes (beta, on by default; GA in 1.27).
# The probes use the plaintext health-only listener (--health-port 50052): the kubelet's
# gRPC probe speaks neither TLS nor auth, and a numeric port is required (no named ports).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: remesh-server
  labels:
    app.kubernetes.io/name: remesh-server
    app.kubernetes.io/component: server
    app.kubernetes.io/part-of: remesh
spec:
  replicas: 3
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: remesh-server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: remesh-server
        app.kubernetes.io/component: server
        app.kubernetes.io/part-of: remesh
    spec:
      # Longer than the longest job: preStop (5 s) + REMESH_DRAIN_TIMEOUT (600 s, = the job
      # time limit) + REMESH_SHUTDOWN_GRACE (5 s) + margin. On SIGTERM the server stops
      # accepting, lets running jobs finish (cancels them at the drain timeout) and exits 0.
      terminationGracePeriodSeconds: 660
      enableServiceLinks: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: remesh-server
      containers:
        - name: remesh-server
          image: registry.example.com/remesh/remesh-server:0.1.0   # push docker/Dockerfile's image here
          imagePullPolicy: IfNotPresent
          env:
            - name: REMESH_LISTEN
              value: "0.0.0.0:50051"
            - name: REMESH_HEALTH_PORT
              value: "50052"
            # One worker per CPU of the limit (rounded up to whole cores).
            - name: REMESH_WORKERS
              valueFrom:
                resourceFieldRef:
                  containerName: remesh-server
                  resource: limits.cpu
                  divisor: "1"
            - name: REMESH_MAX_QUEUE
              value: "8"
            - name: REMESH_MAX_MESH_BYTES
              value: "1073741824"
            - name: REMESH_MAX_VERTICES
              value: "20000000"
            - name: REMESH_JOB_TIME_LIMIT
              value: "600"
            # On SIGTERM the server stops taking jobs, waits up to the drain timeout for the
            # running ones (= the job time limit, so they finish), then closes RPCs after the
            # shutdown grace. terminationGracePeriodSeconds covers preStop + drain + grace.
            - name: REMESH_DRAIN_TIMEOUT
              value: "600"
            - name: REMESH_SHUTDOWN_GRACE
              value: "5"
            # TLS + bearer token (recommended beyond a trusted network): mount the Secret
            # below and uncomment.
            # - name: REMESH_TLS_CERT
            #   value: /etc/remesh/tls/tls.crt
            # - name: REMESH_TLS_KEY
            #   value: /etc/remesh/tls/tls.key
            # - name: REMESH_AUTH_TOKEN_FILE
            #   value: /etc/remesh/token/token
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
            - name: health
              containerPort: 50052
              protocol: TCP
          # The first successful check ends the startup phase (server listening).
          startupProbe:
            grpc:
              port: 50052
            periodSeconds: 2
            timeoutSeconds: 2
            failureThreshold: 30
          # Ready = the Remesh service is SERVING; the server sets it NOT_SERVING when it
          # starts draining, so the pod leaves the endpoints and new jobs go elsewhere.
          readinessProbe:
            grpc:
              port: 50052
              service: remesh.v1.Remesher
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
            successThreshold: 1
          # Live = the process answers its overall health ("" service); only a wedged
          # process fails it, a busy one does not. (The kubelet stops liveness probes once
          # the pod terminates, so the drain's NOT_SERVING does not restart it.) A failed
          # liveness kills after 30 s, not after the long pod grace (Kubernetes >= 1.25).
          livenessProbe:
            grpc:
              port: 50052
              service: ""
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
            terminationGracePeriodSeconds: 30
          # Give the endpoints controller and the clients' DNS/round_robin a moment to drop
          # this pod before the server stops accepting.
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              cpu: "2"
              memory: 4Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: [ALL]
          volumeMounts:
            - name: tmp
              mountPath: /tmp
            # - name: tls
            #   mountPath: /etc/remesh/tls
            #   readOnly: true
            # - name: token
            #   mountPath: /etc/remesh/token
            #   readOnly: true
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 256Mi
        # - name: tls
        #   secret:
        #     secretName: remesh-tls        # kubernetes.io/tls: tls.crt, tls.key
        # - name: token
        #   secret:
        #     secretName: remesh-token      # key "token"
