# kubectl apply -k docker/k8s   (after creating the followahead-maps ConfigMap and the followahead-write-token
# Secret: docker/README.md)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
