"""scripts/report's work, in four parts that only draw what saa_sim says of the runs:
load (the run folders, and saa_sim's summary, statistics, envelope, verdicts and metric
registry), plots (one run's plots and the overview), html (the page's tables and run
sections), campaign (a campaign's section); page puts the page together."""
