# One stable address for the replicas; kube-proxy spreads connections over the ready pods (readinessProbe).
apiVersion: v1
kind: Service
metadata:
  name: followahead
  labels:
    app.kubernetes.io/name: followahead
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: followahead
    app.kubernetes.io/component: planner
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
