# Volumes the whole fleet shares.
#
# The warp cache: ReadWriteMany, because every pod reads and writes it (a warp built on one GPU
# serves all). warpvisd publishes entries atomically (write, then rename) and serialises builds
# of one key with flock-based lock files, which hold on a local filesystem and on NFSv4 (not
# NFSv3 without a lock manager). Pick an RWX class your cluster has: NFS (nfs-subdir / csi-nfs),
# CephFS, EFS, Filestore, Azure Files (SMB: not recommended, its locks are advisory-unsafe).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: warpvis-warp-cache
  labels:
    app.kubernetes.io/name: warpvisd
spec:
  accessModes: ["ReadWriteMany"]
  storageClassName: nfs
  resources:
    requests:
      # Keep above the pods' --warp-cache-mb (200000 MiB), which bounds what the daemons write.
      storage: 250Gi
---
# The datasets: read by every pod, written by none (mounted read-only). Usually a
# PersistentVolume bound to an existing share; volumeName names it.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: warpvis-data
  labels:
    app.kubernetes.io/name: warpvisd
spec:
  accessModes: ["ReadOnlyMany"]
  storageClassName: ""
  volumeName: warpvis-data
  resources:
    requests:
      storage: 1Ti
