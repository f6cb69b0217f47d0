# Tests of the desktop editor. desktop_tests drives real windows against a
# skeletonlab-server process under Xvfb (Mesa's OpenGL; Qt's offscreen
# platform has none); desktop_model_tests (the model library alone),
# desktop_catalog_tests and desktop_view_tests need no display. They link the desktop libraries and
# the client library only (no core), so they do not use skeletonlab_add_test.
find_package(Qt5 5.12 REQUIRED COMPONENTS Test)
find_program(SKELETONLAB_XVFB_RUN xvfb-run)

add_executable(desktop_model_tests document_mirror_test.cc)
# The model alone: its tests need no widget library.
target_link_libraries(desktop_model_tests PRIVATE skeletonlab::desktop_model GTest::gtest_main
                      skeletonlab_warnings)
gtest_discover_tests(desktop_model_tests TEST_PREFIX desktop. DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120)

# The action catalogue, without a window (Qt's offscreen platform).
add_executable(desktop_catalog_tests action_catalog_test.cc)
target_link_libraries(desktop_catalog_tests PRIVATE skeletonlab::desktop GTest::gtest
                      skeletonlab_warnings)
gtest_discover_tests(desktop_catalog_tests TEST_PREFIX desktop. DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

# The view's parts without a display or a server: the camera's framing, the
# node lists of --focus, marker sizes, the quality report's text and the
# progress bar.
add_executable(desktop_view_tests view_test.cc)
target_link_libraries(desktop_view_tests PRIVATE skeletonlab::desktop GTest::gtest
                      skeletonlab_warnings)
gtest_discover_tests(desktop_view_tests TEST_PREFIX desktop. DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 120 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

add_executable(desktop_tests
  desktop_test.cc
  desktop_test_util.cc
  framing_test.cc
  review_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../client/server_process.cc
)
target_include_directories(desktop_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../client)
target_link_libraries(desktop_tests PRIVATE skeletonlab::desktop skeletonlab_free_port Qt5::Test GTest::gtest
                      skeletonlab_warnings)
target_compile_definitions(desktop_tests PRIVATE
  SKELETONLAB_SERVER_BINARY="$<TARGET_FILE:skeletonlab-server>"
  SKELETONLAB_DESKTOP_BINARY="$<TARGET_FILE:skeletonlab-desktop>"
  SKELETONLAB_TEST_DATA_DIR="${SKELETONLAB_TEST_DATA_DIR}")
add_dependencies(desktop_tests skeletonlab-server skeletonlab-desktop)
if(SKELETONLAB_XVFB_RUN)
  # One CTest entry per test, each in its own X server (-a picks a free one).
  # Every desktop test is named desktop.*: ctest -R '^desktop\.' runs them.
  set(_desktop_cases
    ClickSelectsOnTheServerAndDeleteRemovesTheNode
    RubberBandSelectsTheNodesInside
    ResampleThroughItsDialogThenUndo
    BranchingNodeRemovalTransfersLinksStepByStep
    MoveHandleDragIsOneUndoStep
    RefusalIsShownAsReadableMessage
    RenderedFrameShowsEveryNodeKindColour
    ScreenshotOptionWritesThePicture
    TwoDesktopsSeeEachOtherAndConverge
    UndoConflictIsExplained
    HistoryPanelListsRevisionsAndRestores
    SlideDialogIsOneUndoStep
    GenericActionSendsItsOperation
    ColourByTypeGivesTheSomaItsOwnColourAndABall
    ScreenshotOptionColoursByTypeWithALegend
    LockedNodeDoesNotStartADrag
    SelectByTagOrTypeSelectsOnTheServer
    AnnotationActionsFromTheirShortcuts
    ProtectionChoiceOfAnAutomaticOperationsDialog
  )
  # The view (framing_test.cc): framing, zoom, marker sizes, thin meshes.
  set(_desktop_view_cases
    FocusFramesTheGivenNodes
    ZoomMultipliesTheFramedViewsZoom
    FrameSelectionFramesTheSelectedNodes
    FitLeavesAFarOutlierOutInsteadOfMakingTheRestAClump
    NodeMarkersKeepAMinimumAndAMaximumPixelSize
    CrowdedJointsLeaveTheirLinksDrawn
    AMeshThinnerThanAPixelIsOutlined
    TheHemibrainNeuronWithItsOpenMesh
  )
  # Reviewing (review_test.cc): review mode's keys, the reviewers' colours,
  # next unreviewed, comment threads and orphans, the members dialog.
  set(_desktop_review_cases
    ReviewModeKeysMarkAndClearOnTheServer
    ReviewersInTheirColoursAndStaleMarksDashed
    NextUnreviewedSelectsAndFramesTheBranch
    CommentThreadsNestRepliesAndShowWhoResolved
    OrphanedCommentShowsItsMarker
    MembersDialogSharesWithAViewer
  )
  set(_desktop_suite_cases)
  foreach(_case ${_desktop_cases})
    list(APPEND _desktop_suite_cases DesktopTest.${_case})
  endforeach()
  foreach(_case ${_desktop_view_cases})
    list(APPEND _desktop_suite_cases DesktopViewTest.${_case})
  endforeach()
  foreach(_case ${_desktop_review_cases})
    list(APPEND _desktop_suite_cases DesktopReviewTest.${_case})
  endforeach()
  foreach(_case ${_desktop_suite_cases})
    add_test(NAME desktop.${_case}
             COMMAND ${SKELETONLAB_XVFB_RUN} -a -s "-screen 0 1280x1024x24"
                     $<TARGET_FILE:desktop_tests> --gtest_filter=${_case})
    set_tests_properties(desktop.${_case} PROPERTIES TIMEOUT 180
                         ENVIRONMENT "LIBGL_ALWAYS_SOFTWARE=1;QT_QPA_PLATFORM=xcb")
  endforeach()
else()
  message(WARNING "xvfb-run not found: the desktop's GUI tests are not registered")
endif()
