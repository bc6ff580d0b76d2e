# Node drains keep at least one replica serving.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: followahead
  labels:
    app.kubernetes.io/name: followahead
spec:
  minAvailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: followahead
      app.kubernetes.io/component: planner
