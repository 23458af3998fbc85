# Scale on CPU: a busy replica runs one job per worker at ~100 % of a core each. (Queue
# depth as a custom metric would be a better signal once it is exported.) Scale-down is
# slow because a removed pod drains for up to the job time limit.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: remesh-server
  labels:
    app.kubernetes.io/name: remesh-server
    app.kubernetes.io/part-of: remesh
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: remesh-server
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleDown:
      stabilizationWindowSeconds: 600
      policies:
        - type: Pods
          value: 1
          periodSeconds: 300
