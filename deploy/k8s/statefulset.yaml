# warpvisd in Kubernetes: one pod per GPU. A StatefulSet (not a Deployment) so every pod has a
# stable name and DNS entry (warpvisd-0.warpvisd...), which HAProxy's per-pod server lines and
# the operator's logs can rely on. Pods are independent: Parallel start, one-at-a-time rolling
# updates that drain each pod (SIGTERM) before the next.
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: warpvisd
  labels:
    app.kubernetes.io/name: warpvisd
    app.kubernetes.io/component: daemon
spec:
  # The headless Service (service.yaml) that gives the pods their DNS names.
  serviceName: warpvisd
  replicas: 3
  podManagementPolicy: Parallel
  updateStrategy:
    type: RollingUpdate
  selector:
    matchLabels:
      app.kubernetes.io/name: warpvisd
  template:
    metadata:
      labels:
        app.kubernetes.io/name: warpvisd
        app.kubernetes.io/component: daemon
    spec:
      # Longer than --drain-seconds (10) + --stop-timeout (25) below: SIGTERM starts the drain (new
      # sessions refused, viewers told to reconnect, frames in flight finished), then the stop;
      # SIGKILL only after this.
      terminationGracePeriodSeconds: 45
      # The daemon talks to no API server.
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        # Group-writable cache files on volumes that honour fsGroup (NFS usually does not: there
        # the export must let uid/gid 10001 write).
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: warpvisd
          image: registry.example.org/warpvis/warpvisd:0.1.0
          args:
            - --bind
            - 0.0.0.0
            - --port
            - "8080"
            # Kubernetes substitutes $(WARPVIS_TOKEN) from env below (the Secret); it never
            # appears in the manifest.
            - --token
            - $(WARPVIS_TOKEN)
            # The name viewers use (the Ingress host) must pass the DNS-rebinding guard and the
            # origin check, since ingress-nginx passes Host and Origin through.
            - --allow-host
            - warpvis.example.org
            - --allow-origin
            - https://warpvis.example.org
            - --data-root
            - /data
            # One cache for the whole fleet (RWX volume): atomic publication and per-key lock
            # files make every warp built once, by whichever pod needs it first.
            - --warp-cache
            - /cache/warps
            - --warp-cache-mb
            - "200000"
            # The device plugin gives the pod exactly one GPU: take it, and fail loudly rather
            # than fall back to software rendering if the driver is not there.
            - --egl-device
            - hardware
            - --gpu-memory-mb
            - "20000"
            # When full, /readyz answers 503 and the pod leaves the Service's endpoints: new
            # sessions of its datasets go to the next pod on the hash ring until it has room.
            - --max-sessions
            - "16"
            - --drain-seconds
            - "10"
            - --stop-timeout
            - "25"
          env:
            - name: WARPVIS_TOKEN
              valueFrom:
                secretKeyRef:
                  name: warpvisd-token
                  key: token
            # The NVIDIA container toolkit mounts the EGL driver only when asked for "graphics".
            - name: NVIDIA_DRIVER_CAPABILITIES
              value: graphics,compute,utility
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          resources:
            limits:
              nvidia.com/gpu: 1
              memory: 24Gi
            requests:
              cpu: "4"
              memory: 16Gi
          # Ready = accepting new sessions: 503 while draining or full. Checked often, since a
          # stale "ready" sends viewers to a daemon that will refuse them.
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            failureThreshold: 1
            successThreshold: 1
          # Alive = the process answers. Not /readyz: a full or draining daemon is healthy, and
          # restarting it would cut every session it has.
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          # Opening the EGL device and scanning /data can take a while on a cold node.
          startupProbe:
            httpGet:
              path: /healthz
              port: http
            periodSeconds: 5
            failureThreshold: 60
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: warp-cache
              mountPath: /cache
            - name: data
              mountPath: /data
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: warp-cache
          persistentVolumeClaim:
            claimName: warpvis-warp-cache
        - name: data
          persistentVolumeClaim:
            claimName: warpvis-data
            readOnly: true
        # The root filesystem is read-only; the GL driver's shader cache and scratch go here.
        - name: tmp
          emptyDir:
            sizeLimit: 1Gi
