# The daemons' access token. An example only, and not listed in kustomization.yaml, so a
# placeholder token is never deployed by accident. Create the real one with:
#   kubectl -n warpvis create secret generic warpvisd-token --from-literal=token="$(openssl rand -hex 32)"
# Every pod uses the same token: a viewer the fleet moves to another pod reconnects with the
# token it already has.
apiVersion: v1
kind: Secret
metadata:
  name: warpvisd-token
  labels:
    app.kubernetes.io/name: warpvisd
type: Opaque
stringData:
  token: change-me-to-a-long-random-string
