"""The commands: mmpr-plan (`mmpr.plan`), mmpr-verify (`mmpr.verify`), mmpr-view (`mmpr.view`),
mmpr-analyze (`mmpr.analyze`): arguments, exit codes and the files they write."""
