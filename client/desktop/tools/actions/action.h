// What every action file includes: the catalogue's registration
// (tools/operations.h), the handler's context, the command builders, the
// dialogs and the window.
#pragma once

#include <QAction>
#include <QString>
#include <QStringList>
#include <QVector3D>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "client/desktop/model/error_text.h"
#include "client/desktop/tools/action_context.h"
#include "client/desktop/tools/command_parts.h"
#include "client/desktop/tools/commander.h"
#include "client/desktop/tools/interaction.h"
#include "client/desktop/tools/operations.h"
#include "client/desktop/view/dialogs.h"
#include "client/desktop/view/main_window.h"
#include "skeletonlab/v1/catalog.h"
