# Voluntary disruptions (node drains) take at most one replica at a time; each evicted pod
# still gets terminationGracePeriodSeconds to finish its jobs.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: remesh-server
  labels:
    app.kubernetes.io/name: remesh-server
    app.kubernetes.io/part-of: remesh
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: remesh-server
