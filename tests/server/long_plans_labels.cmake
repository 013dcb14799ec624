# Read by ctest after the discovered server_tests. These cases spend nearly all their time
# planning real figures in the daemon (the cube twice or more, a complete no-plan search, a
# Bedlam job kept running while the case works): 10-90 s each unsanitized on 2 cores, five to eight times that under
# the sanitizers, which made the ASan+UBSan run alone longer than CI's 90 minutes. They carry the
# label `long_plans`; the sanitizer presets (CMakePresets.json) skip that label, so the sanitized
# runs cover the store, engine, HTTP and daemon paths through the quicker cases, and these run
# once, unsanitized, in the full suite. Http.ConcurrentSubmissionsFromEightThreads and
# Daemon.SigkillLosesNoAcceptedJob are long too, but stay in the sanitized runs: they are the
# concurrency and crash cases the sanitizers are for.
foreach(test
    Daemon.SigtermDrainsExitsZeroAndRequeuedJobsFinishAfterRestart
    DamagedDatabase.DamagedPageRefusesToStartAndSaysHowToRecover
    DamagedDatabase.IntegrityCheckOnDemandPassesAHealthyFile
    FullDisk.PostAnswers503WithRetryAfterAndKeepsEverythingAccepted
    Http.AJobWithoutAPlanSaysWhy
    Http.DeadlineEndsBoredAndAQueuedTwinIsAnsweredByTheWorkerFromTheCache
    Http.IdenticalRequestGetsTheSameJobAndAMovedCopyTheCache
    Http.RoundTripSubmitPollPlanVal2SolutionsLists
    HttpConventions.PlansAndProgramsAreImmutableWithETagAndContentDigest
    Idempotency.KeyIsRecordedWhenTheAnswerIsCached
    JobStates.QueuedToCancelledAndRunningToSucceededOrNoPlan
    Load.CachedAnswersCountAgainstTheQueueLimit
    Load.CachedCopiesReferToTheStoredPlans
    Load.FinishedJobsArePrunedByAgeNeverALiveOne
    Load.FinishedJobsArePrunedByCountNeverAReferencedPlan
    Load.HealthzAnswersWhileAPostWaitsForTheDatabase
    Load.IdenticalRepostsAreAnsweredFromTheStoreWithoutCacheWork
    Load.TwinWaitsForItsRunningOriginalAndIsAnsweredFromIt
    NoPlanReason.EachNoPlanSaysWhyInWords
    OpenApi.EveryOperationAnswersWithTheDocumentedKeys
    ShapePlans.BadAndUnknownFiltersAnswer400NamingThem
    ShapePlans.EachPlanSaysWhatItWasPlannedFor
    ShapePlans.FilteredListPages
    ShapePlans.FiltersNarrowTheListToOneCell
    ShapePlans.MovedCopyKeepsTheCellsSettingsHash
    StatsWindow.TwoFinishedJobsAreThroughputTwoAndARestartKeepsThem)
  list(FIND server_tests_TESTS ${test} found)  # (not IN_LIST: ctest sets no policies)
  if(NOT found EQUAL -1)
    set_tests_properties(${test} PROPERTIES LABELS long_plans)  # server_tests set no other label
  endif()
endforeach()
# The whole Bedlam job (anytime_test.cc): slow as well (the quick loop skips it), and its own
# timeout, since the job may take up to its 600 s deadline on a slow machine; both cores (it plans on two).
list(FIND server_tests_TESTS Anytime.BedlamJobEndsSucceededWithItsBestProven found)
if(NOT found EQUAL -1)
  set_tests_properties(Anytime.BedlamJobEndsSucceededWithItsBestProven PROPERTIES
                       LABELS "long_plans;slow" TIMEOUT 660 PROCESSORS 2)
endif()
