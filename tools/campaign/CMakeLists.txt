# The fault campaign (issue 7 item 6, ground side): the judge of what the system reported under each fault,
# and the report. `rsms campaign` (tools/rsms/cmd_campaign.cpp) injects the faults and feeds the judge.
rsms_add_library(rsms_campaign SOURCES campaign_observer.cpp campaign_report.cpp estimation_processes.cpp
                 DEPS rsms_fault_plan rsms_idl rsms_netlab rsms_json)
