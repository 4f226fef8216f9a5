"""Preloaded by `mmpr-plan --jobs`'s forkserver only (`mmpr.plan._pool`), before anything else:
the forkserver is then SIGKILLed by the kernel when the mmpr-plan process that started it dies,
even by SIGKILL (`mmpr.plan.die_with_parent`), and its workers, which die with it, too.
Nothing else imports this module: importing it ties the importing process to its parent."""

from mmpr.plan import die_with_parent

die_with_parent()
