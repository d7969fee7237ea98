# shipauto-alerts: the stability monitor's level and its liveliness as IEC 61162-1 alert
# sentences for the bridge alert system (services/alerts/README.md).
service: {name: alerts, log_level: info, status_log_period_s: 10}
dds:
  domain_id: 42
topics:
  # As the monitor offers it; the lease is how a lost monitor is seen.
  stability_status: {name: StabilityStatus, durability: transient_local, liveliness_lease_ms: 2000}
alerts:
  vessel_id: own
  talker: II                  # IEC 61162-1 talker identifier of the sentences
  manufacturer: SHA           # ALF / ACN manufacturer mnemonic code
  format: both                # alr, alf or both
  repeat_s: 30                # ALR: an active, unacknowledged alert is sent again this often
  alc_period_s: 30            # ALF form: the cyclic alert list (ALC) of the active alerts, this often
  heartbeat_s: 60             # HBT heartbeat this often (0: none); no HBT means the service is gone
  monitor_grace_s: 10         # no StabilityStatus writer this long after start: "monitor lost"
  stability_alarm_number: 1   # ALR / ACK alarm numbers
  monitor_alarm_number: 2
  stability_alert_id: 3001    # ALF / ACN alert identifiers
  monitor_alert_id: 3002
output:
  # Where the sentences go: unicast addresses or IPv4 multicast groups.
  destinations:
    - {address: 127.0.0.1, port: 10112}   # set the alert system's address (10110 is the sensor bridge's NMEA input)
  iec_61162_450: false        # true: "UdPbC" datagrams with a tag block (s:, n:)
  source_id: II0001           # the tag block's source
  multicast_ttl: 1
input:
  # ACK / ACN from the bridge alert system (remove to send only).
  listen: {address: 127.0.0.1, port: 10113}
