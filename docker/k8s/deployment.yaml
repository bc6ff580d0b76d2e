# fa-server replicas. The planner is stateless per request (weights and maps are read-only), so any replica can
# answer any POST /v1/plan and the Service spreads them.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: followahead
  labels:
    app.kubernetes.io/name: followahead
    app.kubernetes.io/component: planner
spec:
  replicas: 2
  revisionHistoryLimit: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: followahead
      app.kubernetes.io/component: planner
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: followahead
        app.kubernetes.io/component: planner
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # preStop sleep (the Service drops the pod from its endpoints meanwhile) + SIGTERM: fa-server stops
      # accepting and finishes the plans in flight (each bounded by its deadline_ms), exit 0 within 5 s.
      terminationGracePeriodSeconds: 20
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001  # the Secret's file is group-readable by it (defaultMode 0440)
        seccompProfile:
          type: RuntimeDefault
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels:
              app.kubernetes.io/name: followahead
              app.kubernetes.io/component: planner
      containers:
        - name: fa-server
          image: followahead/fa-server:latest
          imagePullPolicy: IfNotPresent
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          env:
            - name: FA_HOST
              value: 0.0.0.0
            - name: FA_PORT
              value: "8080"
            - name: FA_MAPS
              value: /maps
            # hardware_concurrency() sees the node's cores, not the CPU limit: one planner per CPU of the limit.
            - name: FA_THREADS
              value: "2"
            # Below the memory limit with room for the planners and connections.
            - name: FA_MAP_CACHE_MB
              value: "256"
            - name: FA_LOG_LEVEL
              value: info
            # Map writes need this token (Authorization: Bearer). It comes from the Secret below, never from the
            # command line; with the read-only maps mount writes answer 403 anyway (docker/README.md: a writable
            # volume for one replica).
            - name: FA_WRITE_TOKEN_FILE
              value: /etc/followahead/write-token/token
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 512Mi
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /livez
              port: http
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          startupProbe:
            httpGet:
              path: /livez
              port: http
            periodSeconds: 1
            failureThreshold: 30
          lifecycle:
            preStop:
              exec:
                command: ["/usr/bin/busybox", "sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: maps
              mountPath: /maps
              readOnly: true
            - name: tmp
              mountPath: /tmp
            - name: write-token
              mountPath: /etc/followahead/write-token
              readOnly: true
      volumes:
        # Every replica serves the same maps: a ConfigMap (docker/README.md shows how to make it from map files,
        # at most 1 MiB in all). Editing it updates the mounted files; the map cache notices the change and
        # reloads. PUT /v1/maps would change one replica only, so the mount is read-only.
        - name: maps
          configMap:
            name: followahead-maps
        - name: tmp
          emptyDir:
            sizeLimit: 16Mi
        # kubectl create secret generic followahead-write-token --from-literal=token="$(openssl rand -hex 32)"
        - name: write-token
          secret:
            secretName: followahead-write-token
            defaultMode: 0440
            items:
              - key: token
                path: token
