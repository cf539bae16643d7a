# Entry point through ingress-nginx. The routing key is the dataset in the WebSocket URL
# (/ws?dataset=NAME&token=...): upstream-hash-by hashes it consistently (ketama), so every
# session of one dataset lands on one pod, and a pod that leaves (drain, failure, full) moves
# only its own datasets.
apiVersion: networking.k8s.io/v1
kind: Ingress
metadata:
  name: warpvisd
  labels:
    app.kubernetes.io/name: warpvisd
  annotations:
    nginx.ingress.kubernetes.io/upstream-hash-by: "$arg_dataset"
    # A viewer looking at a still picture sends nothing for minutes: nginx's 60 s default
    # would cut its WebSocket. (ingress-nginx upgrades WebSockets without further settings.)
    nginx.ingress.kubernetes.io/proxy-read-timeout: "3600"
    nginx.ingress.kubernetes.io/proxy-send-timeout: "3600"
    # A pod that just began draining or just got full answers the upgrade with 503 before its
    # readiness probe catches up; try the next pod on the ring instead of showing the viewer an
    # error. The upgrade has no body and the pod did nothing with it, so retrying is safe.
    # (Whether the retry reaches another pod depends on the ingress-nginx version's hash
    # balancer; if it does not, the client's reconnect after the 503 covers it.)
    nginx.ingress.kubernetes.io/proxy-next-upstream: "error timeout http_503"
    nginx.ingress.kubernetes.io/proxy-next-upstream-tries: "3"
    # Frames go out as they are rendered; do not buffer them.
    nginx.ingress.kubernetes.io/proxy-buffering: "off"
spec:
  ingressClassName: nginx
  tls:
    - hosts:
        - warpvis.example.org
      secretName: warpvis-tls
  rules:
    - host: warpvis.example.org
      http:
        paths:
          - path: /
            pathType: Prefix
            backend:
              service:
                name: warpvisd
                port:
                  name: http
