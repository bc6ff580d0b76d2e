# More replicas when the planners are busy: a plan is CPU-bound, so CPU utilisation (of the request) tracks load.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: followahead
  labels:
    app.kubernetes.io/name: followahead
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: followahead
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
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
