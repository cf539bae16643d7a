# kubectl apply -k deploy/k8s   (after creating the Secret: see secret.example.yaml)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
namespace: warpvis
resources:
  - pvc.yaml
  - service.yaml
  - statefulset.yaml
  - ingress.yaml
# secret.example.yaml is deliberately not listed: see the comment in it.
