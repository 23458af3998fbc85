# Headless Service for client-side load balancing. kube-proxy balances connections, not
# RPCs, and a gRPC client keeps one HTTP/2 connection, so a ClusterIP Service would pin
# each client to one pod. With clusterIP: None, DNS returns every ready pod's IP, and a
# client with the target
#   dns:///remesh-headless.<namespace>.svc.cluster.local:50051
# and the service config {"loadBalancingConfig":[{"round_robin":{}}]} spreads its jobs over
# all replicas. Pair it with a server-side max connection age (see docker/README.md) so that
# clients re-resolve and new pods get traffic.
apiVersion: v1
kind: Service
metadata:
  name: remesh-headless
  labels:
    app.kubernetes.io/name: remesh-server
    app.kubernetes.io/part-of: remesh
spec:
  clusterIP: None
  publishNotReadyAddresses: false
  selector:
    app.kubernetes.io/name: remesh-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
