<?xml version="1.0" encoding="UTF-8"?>
<!--
  cybercue DDS Security governance (OMG DDS Security 1.1, builtin Access-Permissions
  plugin). scripts/make-dds-security.sh signs this file with the lab CA into
  governance.p7s; every participant of the lab (host, cockpit) loads the same signed copy.

  What it enforces, on every domain a lab may use (0..232):
  - only participants that authenticate with an identity certificate signed by the lab CA
    may join (allow_unauthenticated_participants false, enable_join_access_control true);
  - every RTPS message, discovery and liveliness included, is encrypted and authenticated
    with AES-GCM (rtps/discovery/liveliness_protection_kind ENCRYPT);
  - on every topic, readers and writers need a grant in their participant's signed
    permissions document (enable_read/write_access_control true), and the data and its
    submessage metadata are encrypted too (data/metadata_protection_kind ENCRYPT).
  Edit it only by re-running the script after the edit: an unsigned or re-worded copy is
  rejected by Fast DDS at participant creation.
-->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range>
          <min>0</min>
          <max>232</max>
        </id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
