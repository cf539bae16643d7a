# Headless Service (clusterIP: None) for the StatefulSet: gives each pod a DNS name
# (warpvisd-0.warpvisd.NAMESPACE.svc) and lists the ready pods, which is what ingress-nginx (it
# talks to the pods directly, not to a cluster IP) and HAProxy's server-template
# (deploy/haproxy/haproxy-dns.cfg) route between. A cluster IP would add kube-proxy's random
# balancing underneath the dataset hash and break stickiness.
apiVersion: v1
kind: Service
metadata:
  name: warpvisd
  labels:
    app.kubernetes.io/name: warpvisd
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: warpvisd
  # Pods that are draining or full (readyz 503) leave the list: no new sessions go there.
  publishNotReadyAddresses: false
  ports:
    - name: http
      port: 8080
      targetPort: http
      protocol: TCP
